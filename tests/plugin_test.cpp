#include <gtest/gtest.h>
TEST(Plugin, Placeholder) {}
