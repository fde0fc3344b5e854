# The Python package, laid out under build/python/shaker: the package's Python files and
# beside them the compiled core, _shaker, built for /usr/bin/python3. Import it with
# PYTHONPATH=build/python.
pybind11_add_module(_shaker NO_EXTRAS src/module.cpp src/live_run.cpp)
target_include_directories(_shaker PRIVATE src)
target_link_libraries(_shaker PRIVATE shaker_phase_flags_pic shaker_eos_pic shaker_normal_form_pic)
set(SHAKER_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/shaker)
set_target_properties(_shaker PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SHAKER_PYTHON_DIR})
file(GLOB SHAKER_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaker/*.py ${CMAKE_CURRENT_SOURCE_DIR}/shaker/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/shaker/py.typed)
foreach(file ${SHAKER_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${SHAKER_PYTHON_DIR}/${name} COPYONLY)
endforeach()
