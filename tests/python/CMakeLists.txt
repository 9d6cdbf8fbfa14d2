# The Python package's tests (pytest, test_*.py here), run by the interpreter the package was
# built for (Debian's /usr/bin/python3, host_sim/python/CMakeLists.txt) with PYTHONPATH at the
# build tree's python/ and WAM_SIM at this build's wam-sim (the runs it is compared with).
get_property(_wam_python_missing GLOBAL PROPERTY WAM_PYTHON_MISSING)
if(TARGET wam_python)
  add_test(NAME python_pytest
    COMMAND sh -c "\"$0\" -c 'import numpy, pytest' 2>/dev/null || { echo \"$0 lacks numpy or pytest: install python3-numpy python3-pytest (scripts/setup)\"; exit 1; }; exec \"$0\" -m pytest -q -p no:cacheprovider \"$1\""
      ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES
    LABELS "python;core;sim;can"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WAM_SIM=$<TARGET_FILE:wam-sim>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600 COST 20)
elseif(_wam_python_missing)
  # Not silently absent: the package is part of the host build, and scripts/setup installs
  # what it needs.
  add_test(NAME python_pytest COMMAND sh -c "echo \"the Python package (import wam) was not built: $0\"; exit 1"
    "${_wam_python_missing}")
  set_tests_properties(python_pytest PROPERTIES LABELS "python;core;sim;can")
endif()
