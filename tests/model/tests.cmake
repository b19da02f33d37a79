# Model-layer tests: tokenizer, safetensors, bundles, the network, parity with the Python reference.
tv_add_layer_tests(model LIBS tv_model)
# Tests that drive the LibTorch modules directly (model/temos_net_torch.h) need torch themselves.
find_package(Torch REQUIRED)
foreach(torch_test test_model_decoder test_model_packed_encoder_layer)
  if(TARGET ${torch_test})
    target_link_libraries(${torch_test} PRIVATE ${TORCH_LIBRARIES})
  endif()
endforeach()
