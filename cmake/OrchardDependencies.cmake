# Every dependency comes from Debian 12 packages (see .ci/deps).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ximgproc stereo quality)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

# PCL pulls in VTK; Debian's VTK Qt module is built against Qt5, so MPI must be
# found first (VTK's config asks for it) and the Qt module must be cut out of
# PCL's imported targets, or CMake mixes Qt5 into our Qt6 binaries.
find_package(MPI COMPONENTS C)
set(_orchard_pcl_components common io sample_consensus segmentation search kdtree filters)
if(ORCHARD_BUILD_GUI)
  # The cloud view draws through PCL's visualizer (on our own render window).
  list(APPEND _orchard_pcl_components visualization)
  # VTK's config (run inside find_package(PCL)) loads Qt5 for its Qt module;
  # Qt5 and Qt6 would both define the versionless Qt:: targets. Always name
  # Qt6:: targets explicitly.
  set(QT_NO_CREATE_VERSIONLESS_TARGETS ON)
endif()
find_package(PCL 1.13 REQUIRED COMPONENTS ${_orchard_pcl_components})
foreach(_pcl_target IN ITEMS pcl_common pcl_io pcl_io_ply pcl_2d pcl_features pcl_filters
                            pcl_search pcl_kdtree pcl_octree pcl_sample_consensus pcl_segmentation
                            pcl_surface pcl_visualization pcl_ml)
  if(TARGET ${_pcl_target})
    get_target_property(_links ${_pcl_target} INTERFACE_LINK_LIBRARIES)
    if(_links)
      list(REMOVE_ITEM _links VTK::GUISupportQt)
      set_target_properties(${_pcl_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${_links}")
    endif()
  endif()
endforeach()

# orchard_core must stay free of Qt and VTK: fail the configure step if a
# direct dependency on either is added (PCL's own I/O module uses VTK inside).
function(orchard_forbid_gui_links target)
  get_target_property(_links ${target} LINK_LIBRARIES)
  foreach(_lib IN LISTS _links)
    if(_lib MATCHES "^(Qt[0-9]?::|VTK::|vtk)")
      message(FATAL_ERROR "${target} must not link Qt or VTK, but links ${_lib}")
    endif()
  endforeach()
endfunction()

# The GUI: Qt6 widgets and VTK's OpenGL renderer, never VTK's Qt module (built
# for Qt5 on Debian) -- widgets/vtk_gl_widget.cpp bridges the two instead.
if(ORCHARD_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGLWidgets Charts Test)
  # Debian's Qt6Charts 6.4 links the versionless Qt:: targets, which we do
  # not create (see above): point them at the Qt6:: ones.
  get_target_property(_charts_links Qt6::Charts INTERFACE_LINK_LIBRARIES)
  string(REGEX REPLACE "(^|;)Qt::" "\\1Qt6::" _charts_links "${_charts_links}")
  set_target_properties(Qt6::Charts PROPERTIES INTERFACE_LINK_LIBRARIES "${_charts_links}")
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonMath CommonTransforms
    FiltersSources RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle)
  set(ORCHARD_VTK_LIBRARIES
    VTK::CommonCore VTK::CommonDataModel VTK::CommonMath VTK::CommonTransforms
    VTK::FiltersSources VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType
    VTK::InteractionStyle)
endif()

# Robot recordings (core/io/bag). ROS 2 bags need only sqlite3. ROS 1 bags are
# read through Debian's rosbag_storage and sensor_msgs (librosbag-storage-dev,
# libsensor-msgs-dev); without them a .bag is refused with that advice. Their
# headers pull in ROS 2's pluginlib, class_loader, rcpputils, rcutils and
# ament_index, whose Debian packages install under include/<package>, so only
# the one source file that reads ROS 1 bags sees those folders.
find_package(SQLite3 REQUIRED)
find_path(ORCHARD_ROSBAG_INCLUDE rosbag/bag.h)
find_path(ORCHARD_SENSOR_MSGS_INCLUDE sensor_msgs/PointCloud2.h)
find_library(ORCHARD_ROSBAG_LIB rosbag_storage)
set(_orchard_ros1_libs)
foreach(_lib roscpp_serialization rostime cpp_common roslz4 console_bridge bz2)
  find_library(ORCHARD_ROS1_${_lib} ${_lib})
  list(APPEND _orchard_ros1_libs ${ORCHARD_ROS1_${_lib}})
endforeach()
set(ORCHARD_ROS1_INCLUDES)
foreach(_pkg pluginlib class_loader rcpputils rcutils ament_index_cpp)
  if(EXISTS "/usr/include/${_pkg}")
    list(APPEND ORCHARD_ROS1_INCLUDES "/usr/include/${_pkg}")
  endif()
endforeach()
if(ORCHARD_ROSBAG_INCLUDE AND ORCHARD_SENSOR_MSGS_INCLUDE AND ORCHARD_ROSBAG_LIB AND EXISTS "/usr/include/pluginlib")
  set(ORCHARD_HAVE_ROS1 ON)
  set(ORCHARD_ROS1_LIBS ${ORCHARD_ROSBAG_LIB} ${_orchard_ros1_libs})
  message(STATUS "ROS 1 bags: through rosbag_storage")
else()
  set(ORCHARD_HAVE_ROS1 OFF)
  message(STATUS "ROS 1 bags: not read (install librosbag-storage-dev libsensor-msgs-dev)")
endif()
