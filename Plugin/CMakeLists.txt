paraview_add_plugin(MaterialDeformation
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES MaterialDeform::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  # MaterialDeform.xml first: AnisotropicDeform's proxy inherits from MaterialDeform's, and
  # the GUI aborts on a base proxy it has not seen yet.
  SERVER_MANAGER_XML
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/MaterialDeform.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/AnisotropicDeform.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/LearnStiffness.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/PaintStiffness.xml")
