rt_test(test_app SOURCES test_cli.cpp test_signals.cpp LIBS rt_app)
