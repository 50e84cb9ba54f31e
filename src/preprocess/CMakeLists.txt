rt_library(rt_preprocess SOURCES preprocessor.cpp voxel_grid.cpp DEPS rt_core)
