solspace_module(mbs
  SOURCES system.cpp motion.cpp elements.cpp integrator.cpp statics.cpp
  DEPS solspace::core Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS Boost::headers)
