# Test suite: one gtest binary per layer, labelled per ../shared/docs/testing.md.
