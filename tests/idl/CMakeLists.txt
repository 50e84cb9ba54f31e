# The IDL is the whole DDS contract (issue 24): a subscriber built from
# idl/roadside.idl with plain idlc and cc, outside these targets, talks to the
# daemon; mismatched types are refused loudly; the next release's trailing
# fields work both ways.
add_test(NAME idl.contract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/idl_contract_check.sh $<TARGET_FILE:roadside-tracker> $<TARGET_FILE:roadside-echo>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(idl.contract PROPERTIES LABELS "e2e;dds" TIMEOUT 180)
