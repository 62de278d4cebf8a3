# Dataset folders: manifest, frame index, and the pass reader's checks.
rivermap_gtest(test_dataset
  SOURCES dataset_test.cpp
  DEPS rivermap::dataset)
