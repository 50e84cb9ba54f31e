# Operations checks: the systemd unit, the system call filter, the Debian
# package and the DDS-security PKI. Shell scripts, each a CTest test; exit 77
# means "skipped" (with the reason printed), e.g. while a target is not built.
set(RT_UNIT ${PROJECT_SOURCE_DIR}/systemd/roadside-tracker.service)
set(RT_DAEMON $<TARGET_FILE:roadside-tracker>)

function(rt_script_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${ARG_COMMAND} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                                          SKIP_RETURN_CODE 77)
endfunction()

rt_script_test(ops.unit_verify LABELS ops
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${RT_UNIT} "${RT_DAEMON}")
rt_script_test(ops.unit_security LABELS ops
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/unit_security.sh ${RT_UNIT} 2.0)

# The system call filter allows everything the daemon does (issue 6, item 1).
set(RT_ECHO $<TARGET_FILE:roadside-echo>)
rt_script_test(ops.syscall_filter LABELS ops TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/daemon_syscalls.sh ${RT_UNIT} "${RT_DAEMON}" "${RT_ECHO}")
rt_script_test(ops.syscall_filter_selftest LABELS ops TIMEOUT 60
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/syscall_filter_selftest.sh ${RT_UNIT})

# The Debian package (issue 6, item 3). Label "package": it runs cpack, and
# ops.package_install changes this machine (dpkg -i, then purge), so the lead
# decides where these run (ctest -L package / -LE package).
set(RT_PACKAGED_PROGRAMS roadside-tracker roadside-echo roadside-sim roadside-eval roadside-view
                         roadside-decode roadside-bench)
rt_script_test(ops.package_contents LABELS "ops;package" TIMEOUT 300
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_check.sh ${PROJECT_BINARY_DIR} ${RT_PACKAGED_PROGRAMS})
rt_script_test(ops.package_install LABELS "ops;package" TIMEOUT 300
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_smoke.sh ${PROJECT_BINARY_DIR})
set_tests_properties(ops.package_contents ops.package_install PROPERTIES RESOURCE_LOCK rt_cpack)

# DDS Security (issue 7, item 5): the test PKI verifies, and with it a permitted
# subscriber receives the daemon's topic while an impostor and a denied one do not.
add_executable(rt_secure_probe secure_probe.cpp)
target_link_libraries(rt_secure_probe PRIVATE rt_idl CycloneDDS::ddsc)
rt_warnings(rt_secure_probe)
set(RT_SECURE_PROBE $<TARGET_FILE:rt_secure_probe>)
rt_script_test(ops.dds_security LABELS ops TIMEOUT 90
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_security_check.sh "${RT_SECURE_PROBE}" "${RT_DAEMON}" "${RT_ECHO}")

# The container recipe, statically (no Docker engine on the development machines).
rt_script_test(ops.docker_recipe LABELS ops
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker_check.sh)
rt_script_test(ops.cyclone_unicast LABELS ops TIMEOUT 60
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_unicast_check.sh "${RT_SECURE_PROBE}")
# The same, over the daemon's own end-to-end and sd_notify tests (the daemon
# started by those harnesses; only its processes are checked).
foreach(harness test_daemon_e2e test_sd_notify)
  rt_script_test(ops.syscall_filter.${harness} LABELS ops TIMEOUT 200
    COMMAND env TRACE_EXE=roadside-tracker bash ${CMAKE_CURRENT_SOURCE_DIR}/syscall_filter_check.sh
            ${RT_UNIT} 0 -- $<TARGET_FILE:${harness}>)
endforeach()
