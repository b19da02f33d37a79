// TEMPORARY scaffold so the model library has a translation unit until issue 4 lands.
namespace tv {
const char* model_layer_name() { return "model"; }
}  // namespace tv
