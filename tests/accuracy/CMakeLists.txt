# Accuracy over the scenario library (issue 4, item 11): the simulator writes
# each scenario's capture and ground truth, the daemon replays it, the
# evaluator scores it, and tools/accuracy.py pools the figures and asserts the
# observer's targets (--check: exit 1 when an asserted target is missed).
# Seeds are fixed in the scenario files, so the run is deterministic. The
# library scenarios are the short versions (10-15 s each); the whole run takes
# about 10 s here. Every pooled target is asserted (OPEN in tools/accuracy.py,
# the targets not met yet, is empty), and every per-scene target (PER_SCENE)
# except those PER_SCENE_OPEN lists with the figure they have. The long
# versions (tools/accuracy.py --long 6, 90 s) and the random train and test
# scenes (--scenes train, --scenes test; docs/accuracy.md) are run by hand.
add_test(NAME accuracy.library COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/accuracy.py --check --build ${PROJECT_BINARY_DIR})
set_tests_properties(accuracy.library PROPERTIES LABELS accuracy TIMEOUT 400)
# The scenario issue's end-to-end test: one short scenario (five people
# walking together who split at a corner, and a car), simulator -> daemon
# -> evaluator, with EVERY target of the observer issue asserted (--strict:
# nothing excused by OPEN). It was the first library scenario on which the
# tracker met every target.
add_test(NAME accuracy.short_strict COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/accuracy.py --check --strict
         --build ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tests/scenarios/pedestrian_group_split.yaml)
set_tests_properties(accuracy.short_strict PROPERTIES LABELS accuracy TIMEOUT 200)
# The random scenes' generator (tools/scenegen.py): fixed, disjoint train and
# test sets, every scene loads in the simulator and holds the protocol.
add_test(NAME accuracy.scenegen COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/accuracy/test_scenegen.py --build ${PROJECT_BINARY_DIR})
set_tests_properties(accuracy.scenegen PROPERTIES LABELS sim TIMEOUT 120)
