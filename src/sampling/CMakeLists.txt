solspace_module(sampling
  SOURCES sampling.cpp
  DEPS solspace::core
  PRIVATE_DEPS Boost::headers)
