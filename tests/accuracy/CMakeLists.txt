# Accuracy over the scenario library (issue 4, item 11): the simulator writes
# each scenario's capture and ground truth, the daemon replays it, the
# evaluator scores it, and tools/accuracy.py pools the figures and asserts the
# observer's targets (--check: exit 1 when an asserted target is missed).
# Seeds are fixed in the scenario files, so the run is deterministic. The
# library scenarios are already short (10-15 s each); the whole run takes
# about 10 s here. Targets not met yet are listed in OPEN in tools/accuracy.py
# (reported as MISSED, not asserted); every other target is asserted.
if(TARGET roadside-sim AND TARGET roadside-tracker AND TARGET roadside-eval)
  add_test(NAME accuracy.library COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/accuracy.py --check --build ${PROJECT_BINARY_DIR})
  set_tests_properties(accuracy.library PROPERTIES LABELS accuracy TIMEOUT 400)
endif()
