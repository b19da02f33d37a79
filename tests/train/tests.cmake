# Training-layer tests: the label phrasings, the dataset cache, the trainer (a smoke run and the
# overfit run on real clips).
tv_add_layer_tests(train LIBS tv_train tv_model)
