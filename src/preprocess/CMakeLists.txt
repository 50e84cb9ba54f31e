rt_library(rt_preprocess SOURCES preprocessor.cpp voxel_grid.cpp background_model.cpp DEPS rt_core)
