# estimator tests
