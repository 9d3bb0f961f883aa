#include <gtest/gtest.h>
TEST(Assertions, Placeholder) {}
