# The container test (label docker): builds docker/Dockerfile and drives the container with the
# host's gsph. Exit 77 (no Docker daemon can run here) is reported by ctest as skipped.
if(TARGET gsph)
  add_test(NAME docker.deployment
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker_test.sh --client $<TARGET_FILE:gsph>)
  set_tests_properties(docker.deployment PROPERTIES LABELS docker SKIP_RETURN_CODE 77 TIMEOUT 5400
                                                    RUN_SERIAL ON)
endif()
