# The Python package `shapeprint` (pybind11): the extension module and the pure-Python files are
# put together under <build>/python/shapeprint, importable with PYTHONPATH=<build>/python, and
# installed into Debian's dist-packages.
pybind11_add_module(_shapeprint
  src/module.cpp
  src/geometry.cpp
  src/fingerprint.cpp
  src/store.cpp
  src/alignment.cpp
  src/duplicates.cpp
)
target_link_libraries(_shapeprint PRIVATE shapeprint_applications)
set_target_properties(_shapeprint PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/shapeprint)
file(GLOB SHAPEPRINT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shapeprint/*.py)
foreach(file ${SHAPEPRINT_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_BINARY_DIR}/python/shapeprint/${name} COPYONLY)
endforeach()
set(SHAPEPRINT_PYTHON_DIR lib/python3/dist-packages/shapeprint)
install(TARGETS _shapeprint LIBRARY DESTINATION ${SHAPEPRINT_PYTHON_DIR})
install(FILES ${SHAPEPRINT_PYTHON_FILES} DESTINATION ${SHAPEPRINT_PYTHON_DIR})
