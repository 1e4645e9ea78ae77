# The study driver's tiny preset (one resolution per method, seconds): keeps it from rotting.
if(NOT TARGET gsph_study)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench/study ${CMAKE_BINARY_DIR}/bench/study)
endif()
add_test(NAME gsph_study.tiny
         COMMAND gsph_study preset tiny --out ${CMAKE_CURRENT_BINARY_DIR}/study_tiny --check)
set_tests_properties(gsph_study.tiny PROPERTIES LABELS integration FIXTURES_SETUP study_tiny TIMEOUT 120)
# The same preset with two runs at once, each in a child process.
add_test(NAME gsph_study.tiny_jobs
         COMMAND gsph_study preset tiny --out ${CMAKE_CURRENT_BINARY_DIR}/study_tiny_jobs --jobs 2 --check)
set_tests_properties(gsph_study.tiny_jobs PROPERTIES LABELS integration FIXTURES_SETUP study_tiny_jobs TIMEOUT 120)
# Charts and summary from the tiny run (Debian python3-numpy / python3-matplotlib).
find_program(GSPH_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(GSPH_SYSTEM_PYTHON)
  add_test(NAME gsph_study.tiny_plots
           COMMAND ${GSPH_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/bench/study/plot_study.py
                   --csv ${CMAKE_CURRENT_BINARY_DIR}/study_tiny/runs.csv --out ${CMAKE_CURRENT_BINARY_DIR}/study_tiny --check)
  set_tests_properties(gsph_study.tiny_plots PROPERTIES LABELS integration FIXTURES_REQUIRED study_tiny TIMEOUT 120)
  add_test(NAME gsph_study.tiny_jobs_same_rows
           COMMAND ${GSPH_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/same_runs.py
                   ${CMAKE_CURRENT_BINARY_DIR}/study_tiny/runs.csv ${CMAKE_CURRENT_BINARY_DIR}/study_tiny_jobs/runs.csv)
  set_tests_properties(gsph_study.tiny_jobs_same_rows PROPERTIES LABELS integration
                       FIXTURES_REQUIRED "study_tiny;study_tiny_jobs" TIMEOUT 60)
  # --resume keeps measured rows and runs the rest.
  add_test(NAME gsph_study.tiny_resume
           COMMAND ${GSPH_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/resume_check.py $<TARGET_FILE:gsph_study> tiny
                   ${CMAKE_CURRENT_BINARY_DIR}/study_tiny/runs.csv ${CMAKE_CURRENT_BINARY_DIR}/study_tiny_resume --jobs 2)
  set_tests_properties(gsph_study.tiny_resume PROPERTIES LABELS integration FIXTURES_REQUIRED study_tiny TIMEOUT 120)
endif()
