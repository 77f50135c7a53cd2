# The frugal box mode: GPs of the requirement margins choose where the true
# model is evaluated; the statements are made on the true model.
solspace_module(frugal
  SOURCES margin_gp.cpp frugal_box.cpp
  DEPS solspace::core solspace::models solspace::sampling solspace::box solspace::surrogate)
