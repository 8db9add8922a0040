# Trajectory optimization tests (engine/trajopt/). References: Eigen's dense
# LLT, a chained Rosenbrock problem with a known minimizer, central finite
# differences, an independent FK of the original object through the VKC's
# object links, and the spline's closed-form derivatives; the time scaling
# against finite differences of its own samples.
automoma_add_test(NAME trajopt_banded_solver_test SOURCES banded_solver_test.cc
  LIBS automoma_trajopt LABELS trajopt)
automoma_add_test(NAME trajopt_vkc_test SOURCES trajopt_vkc_test.cc
  LIBS automoma_trajopt automoma_vkc automoma_objects automoma_kinematics LABELS trajopt)
automoma_add_test(NAME trajopt_residual_term_test SOURCES residual_term_test.cc
  LIBS automoma_trajopt automoma_vkc automoma_objects automoma_kinematics LABELS trajopt)
automoma_add_test(NAME trajopt_time_scaling_test SOURCES time_scaling_test.cc
  LIBS automoma_trajopt LABELS trajopt)
