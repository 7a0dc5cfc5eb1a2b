# The Python package (python/) with pytest from Debian: against the command line (BOPBOP), on a
# real Dask scheduler and workers, and the example notebook run headless.
set(python_test_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BOPBOP=$<TARGET_FILE:bopbop>;BOPBOP_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
foreach(name package distributed notebook)
  add_test(NAME python_${name}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_test_env}" TIMEOUT 600)
endforeach()
