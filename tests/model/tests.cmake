# Model-layer tests: tokenizer, safetensors, bundles, the network, parity with the Python reference.
tv_add_layer_tests(model LIBS tv_model)
