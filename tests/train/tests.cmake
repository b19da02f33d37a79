# Training-layer tests: the label phrasings, the dataset cache, the losses, the trainer (a smoke run
# and the overfit run on real clips).
tv_add_layer_tests(train LIBS tv_train tv_model)
# The loss test calls the trainer's tensor functions (train/train_torch.h) and needs torch itself.
find_package(Torch REQUIRED)
target_link_libraries(test_train_losses PRIVATE ${TORCH_LIBRARIES})
