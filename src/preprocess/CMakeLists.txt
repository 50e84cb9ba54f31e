rt_library(rt_preprocess SOURCES preprocessor.cpp DEPS rt_core Eigen3::Eigen)
