# The IDL is the whole DDS contract (issue 24): a subscriber built from
# idl/roadside.idl with plain idlc and cc, outside these targets, talks to the
# daemon; mismatched types are refused loudly; the next release's trailing
# fields work both ways. The script fails when a binary is not built.
if(TARGET roadside-tracker)
  set(RT_CONTRACT_DAEMON $<TARGET_FILE:roadside-tracker>)
else()
  set(RT_CONTRACT_DAEMON "")
endif()
if(TARGET roadside-echo)
  set(RT_CONTRACT_ECHO $<TARGET_FILE:roadside-echo>)
else()
  set(RT_CONTRACT_ECHO "")
endif()
add_test(NAME idl.contract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/idl_contract_check.sh "${RT_CONTRACT_DAEMON}" "${RT_CONTRACT_ECHO}"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(idl.contract PROPERTIES LABELS "e2e;dds" TIMEOUT 180)
