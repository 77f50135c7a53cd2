# Component design (steps 3 and 4 of the method): cascading the system box to
# component requirements, and finding design details by optimisation or DoE.
solspace_module(component
  SOURCES cascade.cpp optimize.cpp doe.cpp
  DEPS solspace::core solspace::sampling solspace::models solspace::problem
  PRIVATE_DEPS NLopt::nlopt)
