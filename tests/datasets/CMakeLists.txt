# datasets tests
