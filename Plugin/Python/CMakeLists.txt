# The Python package `materialdeformation`: the wrapped filters module (an extension module,
# vtkMaterialDeformFilters.so) and an __init__.py that imports its classes. Both go to ParaView's
# Python directory (Debian: lib/python3/dist-packages), in the build tree as in the install tree,
# so the build tree needs only PYTHONPATH=<build>/lib/python3/dist-packages.
set(_md_python_destination "${PARAVIEW_PYTHONPATH}")
vtk_module_wrap_python(
  MODULES MaterialDeform::Filters
  TARGET MaterialDeformPythonModules
  PYTHON_PACKAGE "materialdeformation"
  MODULE_DESTINATION "${_md_python_destination}"
  # Adds $ORIGIN/<relative path> to the extension's install RPATH: the filters library lives in
  # the plugin's directory, not on the loader's default path.
  LIBRARY_DESTINATION "${MATERIALDEFORM_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/MaterialDeformation"
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF
  COMPONENT python)

set(_md_init "${CMAKE_BINARY_DIR}/${_md_python_destination}/materialdeformation/__init__.py")
configure_file(materialdeformation/__init__.py "${_md_init}" COPYONLY)
install(
  FILES "${_md_init}"
  DESTINATION "${_md_python_destination}/materialdeformation"
  COMPONENT python)
