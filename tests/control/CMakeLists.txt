# control tests
