# The `drillkit` Python module (docs/python.md): the compiled _drillkit beside the package's
# __init__.py, in the build tree at python/drillkit/ (for the tests) and installed by
# `cmake --install` into the interpreter's dist-packages under the prefix
# (/usr/local/lib/python3.X/dist-packages by default, on Debian's sys.path).
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(drillkit_python module.cc)
target_link_libraries(drillkit_python PRIVATE drillkit::pipeline drillkit::control
                                              drillkit::sim)
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/drillkit)
set_target_properties(drillkit_python PROPERTIES OUTPUT_NAME _drillkit
                                                 LIBRARY_OUTPUT_DIRECTORY ${package_dir})
configure_file(drillkit/__init__.py ${package_dir}/__init__.py COPYONLY)

set(DRILLKIT_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the drillkit package, under the prefix")
install(TARGETS drillkit_python LIBRARY DESTINATION ${DRILLKIT_PYTHON_INSTALL_DIR}/drillkit)
install(FILES drillkit/__init__.py DESTINATION ${DRILLKIT_PYTHON_INSTALL_DIR}/drillkit)
