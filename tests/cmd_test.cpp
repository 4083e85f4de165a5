// tests/cmd_test.cpp: the command line's own helpers: --memory-limit sizes and their messages.
#include <gtest/gtest.h>

#include <stdexcept>

#include "src/cmd/memory.h"

namespace qjulia::cmd {
namespace {

TEST(ByteSize, UnitsArePowersOf1024WithOrWithoutB) {
    constexpr std::size_t kKi = 1024, kMi = kKi * 1024, kGi = kMi * 1024;
    EXPECT_EQ(parseByteSize("65536"), 65536u);
    EXPECT_EQ(parseByteSize("1K"), kKi);
    EXPECT_EQ(parseByteSize("512M"), 512 * kMi);
    EXPECT_EQ(parseByteSize("512m"), 512 * kMi);
    EXPECT_EQ(parseByteSize("8G"), 8 * kGi);
    EXPECT_EQ(parseByteSize("8GB"), 8 * kGi);
    EXPECT_EQ(parseByteSize("8GiB"), 8 * kGi);
    EXPECT_EQ(parseByteSize("1.5G"), kGi + kGi / 2);
    EXPECT_EQ(parseByteSize("2T"), 2 * kGi * 1024);
}

TEST(ByteSize, AnythingElseIsBadInputNamingTheFlag) {
    for (const char* bad : {"", "G", "abc", "-1G", "0", "0M", "8X", "8 G", "8GG", "nan", "inf"}) {
        try {
            (void)parseByteSize(bad);
            ADD_FAILURE() << "'" << bad << "' was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("--memory-limit"), std::string::npos) << bad;
            EXPECT_NE(std::string(e.what()).find("512M"), std::string::npos) << bad;
        }
    }
}

TEST(ByteSize, FormatsInTheLargestFittingUnit) {
    EXPECT_EQ(formatBytes(512), "512 bytes");
    EXPECT_EQ(formatBytes(1536), "1.5 KiB");
    EXPECT_EQ(formatBytes(3.0 * 1024 * 1024 * 1024), "3.0 GiB");
    EXPECT_GT(defaultMemoryLimit(), std::size_t(0));
}

}  // namespace
}  // namespace qjulia::cmd
