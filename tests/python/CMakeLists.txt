# The Python client (clients/python) against a gsphd it starts on 127.0.0.1: upload, submit,
# watch with a callback, fetch, errors, and the h5py / matplotlib example. Debian's interpreter
# is preferred: it is the one python3-grpcio, python3-h5py and python3-matplotlib install into.
find_program(GSPH_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GSPH_PYTHON3)
  find_program(GSPH_PYTHON3 NAMES python3)
endif()
if(NOT GSPH_PYTHON3)
  message(WARNING "no python3: the Python client test is not registered (scripts/install_deps.sh installs it)")
  return()
endif()
add_test(NAME python_client.integration
         COMMAND ${GSPH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/client_test.py --gsphd $<TARGET_FILE:gsphd>
                 --example ${PROJECT_SOURCE_DIR}/examples/python/elastic_disc.py)
set_tests_properties(python_client.integration PROPERTIES LABELS integration TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python;OMP_NUM_THREADS=1")
