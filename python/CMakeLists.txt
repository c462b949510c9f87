# The Python package `pileplan`: the extension module _pileplan (pybind11) and the package's
# Python files, assembled in build/python/pileplan/ so that PYTHONPATH=build/python finds it.
set(PILEPLAN_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/pileplan)

# NO_EXTRAS: no LTO (a long serial link on 2 cores, and a linker warning), no stripping.
pybind11_add_module(_pileplan NO_EXTRAS
  src/module.cpp
  src/bind_scene.cpp
  src/bind_support.cpp
  src/bind_planning.cpp
  src/bind_robot.cpp
  src/bind_perception.cpp
  src/bind_monitoring.cpp
  src/bind_simulation.cpp
)
target_link_libraries(_pileplan PRIVATE pileplan::simulation pileplan::perception
  pileplan::grounding pileplan::planner nlohmann_json::nlohmann_json)
pileplan_target_options(_pileplan)
set_target_properties(_pileplan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PILEPLAN_PYTHON_PACKAGE_DIR})

# The Python files are copied beside the module (configure_file reruns CMake when one changes).
set(PILEPLAN_PYTHON_FILES __init__.py)
foreach(f ${PILEPLAN_PYTHON_FILES})
  configure_file(pileplan/${f} ${PILEPLAN_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS _pileplan LIBRARY DESTINATION ${PILEPLAN_PYTHON_INSTALL_DIR}/pileplan)
foreach(f ${PILEPLAN_PYTHON_FILES})
  install(FILES pileplan/${f} DESTINATION ${PILEPLAN_PYTHON_INSTALL_DIR}/pileplan)
endforeach()

# The pytest suite, one CTest per file, against the module in build/python.
if(PILEPLAN_BUILD_TESTS)
  file(GLOB PILEPLAN_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${PILEPLAN_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PILEPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PILEPLAN_BINARY=$<TARGET_FILE:pileplan>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
