# The Python package lands in build/python/symcorr/ (native part: _native*.so).
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python used for the module (Debian's, as Blender)")
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

file(GLOB SYMCORR_BIND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(symcorr_python ${SYMCORR_BIND_SOURCES})
set_target_properties(symcorr_python PROPERTIES
  OUTPUT_NAME _native
  LIBRARY_OUTPUT_DIRECTORY ${SYMCORR_PYTHON_DIR}/symcorr)
target_link_libraries(symcorr_python PRIVATE symcorr_core)

# Copy the pure-Python part of the package next to the extension.
file(GLOB SYMCORR_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/symcorr/*.py)
foreach(f ${SYMCORR_PY_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${SYMCORR_PYTHON_DIR}/symcorr/${n} COPYONLY)
endforeach()
