paraview_add_plugin(MaterialDeformation
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES MaterialDeform::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/AnisotropicDeform.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/LearnStiffness.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/MaterialDeform.xml")
