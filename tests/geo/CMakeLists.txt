rt_test(test_geo SOURCES test_georeferencer.cpp LIBS rt_geo LABELS unit)
