"""TDGL amplitude equations of sheared granular flow, as py-pde PDEs, with a fast solver."""
