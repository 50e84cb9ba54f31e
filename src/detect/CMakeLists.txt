rt_library(rt_detect SOURCES euclidean_clusterer.cpp box_fitting.cpp detector.cpp person_split.cpp DEPS rt_core)
