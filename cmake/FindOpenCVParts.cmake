# Finds the OpenCV modules seekd uses (core, imgproc, imgcodecs, and for
# recognition flann, features2d, calib3d, and dnn for the category detector) from Debian's split
# -dev packages, which ship headers and libraries but no OpenCVConfig.cmake.
# Defines imported targets OpenCV::core, OpenCV::imgproc, OpenCV::imgcodecs,
# OpenCV::flann, OpenCV::features2d, OpenCV::calib3d, OpenCV::dnn.
find_path(OpenCVParts_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_seekd_cv_vars OpenCVParts_INCLUDE_DIR)
foreach(_module core imgproc imgcodecs flann features2d calib3d dnn)
  find_library(OpenCVParts_${_module}_LIBRARY opencv_${_module})
  list(APPEND _seekd_cv_vars OpenCVParts_${_module}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVParts REQUIRED_VARS ${_seekd_cv_vars})
if(OpenCVParts_FOUND)
  foreach(_module core imgproc imgcodecs flann features2d calib3d dnn)
    if(NOT TARGET OpenCV::${_module})
      add_library(OpenCV::${_module} UNKNOWN IMPORTED)
      set_target_properties(OpenCV::${_module} PROPERTIES
        IMPORTED_LOCATION "${OpenCVParts_${_module}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVParts_INCLUDE_DIR}")
    endif()
  endforeach()
  set_property(TARGET OpenCV::imgproc APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::core)
  set_property(TARGET OpenCV::imgcodecs APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::imgproc)
  set_property(TARGET OpenCV::flann APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::core)
  set_property(TARGET OpenCV::features2d APPEND PROPERTY INTERFACE_LINK_LIBRARIES
    OpenCV::flann OpenCV::imgproc)
  set_property(TARGET OpenCV::calib3d APPEND PROPERTY INTERFACE_LINK_LIBRARIES
    OpenCV::features2d)
  set_property(TARGET OpenCV::dnn APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::imgproc)
endif()
