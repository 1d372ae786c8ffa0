add_library(nsq_core
  model.cpp
  notes.cpp
  model_perturbation.cpp
  urdf_loader.cpp
  kinematics.cpp
  dynamics.cpp
  pseudo_inverse.cpp
  nullspace_projector.cpp
  null_space_quality.cpp
  null_axis.cpp
  singularity.cpp
  projected_force.cpp
  repulsive_field.cpp
  avoidance_controller.cpp
  tracking_task.cpp
  posture_task.cpp
  response_metrics.cpp
)
add_library(nsq::core ALIAS nsq_core)
target_include_directories(nsq_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nsq_core
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge)
target_compile_options(nsq_core PRIVATE ${NSQ_WARNINGS})
