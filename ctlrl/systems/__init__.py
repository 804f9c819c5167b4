"""Plants as pure batched functions: (3.14), (4.7), (4.8), (5.24)/(6.21), RK4, delays, Appendix A."""
