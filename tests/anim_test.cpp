// tests/anim_test.cpp: frame selection, shards, output names, the shared manifest, the
// background writer and contact sheets.
#include <OpenImageIO/imagebuf.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "src/anim/contact_sheet.h"
#include "src/anim/frames.h"
#include "src/anim/manifest.h"
#include "src/anim/serial_worker.h"
#include "src/io/image_writer.h"
#include "test_support.h"

namespace qjulia::anim {
namespace {

using testing::Random;

// ---- Frames, shards and names ----------------------------------------------------------------

TEST(Frames, RangesParseAndReject) {
    const FrameRange r = parseFrameRange("3-11:4", 20);
    EXPECT_EQ(selectItems(r, {0, 1, ""}), (std::vector<int>{3, 7, 11}));
    EXPECT_EQ(selectItems(parseFrameRange("5", 20), {0, 1, ""}), (std::vector<int>{5}));
    for (const char* bad : {"", "a-b", "5-3", "0-20", "-1-3", "0-5:0", "1-2-3", "3:"})
        EXPECT_THROW(parseFrameRange(bad, 20), UsageError) << bad;
}

TEST(Frames, ShardsAreDisjointAndCoverTheRange) {
    Random<double> rng(9005);
    for (int n = 0; n < 200; ++n) {
        const int count = 1 + int(rng.uniform(0, 300));
        const int first = int(rng.uniform(0, count - 1)), step = 1 + n % 4;
        const FrameRange range{first, count - 1, step};
        const std::vector<int> all = selectItems(range, {0, 1, ""});
        const int shards = 1 + n % 9;
        std::multiset<int> covered;
        for (int i = 0; i < shards; ++i)
            for (int f : selectItems(range, parseShard(fmt::format("{}/{}", i, shards)))) {
                EXPECT_EQ(f % shards, i);
                covered.insert(f);
            }
        ASSERT_EQ(std::vector<int>(covered.begin(), covered.end()), all) << "case " << n;
    }
    for (const char* bad : {"1/1", "-1/2", "2", "a/b", "0/0", "3/2"})
        EXPECT_THROW(parseShard(bad), UsageError) << bad;
}

// The environment shardFromEnvironment sees in these tests.
std::map<std::string, std::string>& fakeVariables() {
    static std::map<std::string, std::string> v;
    return v;
}
const char* lookup(const char* name) {
    const auto it = fakeVariables().find(name);
    return it == fakeVariables().end() ? nullptr : it->second.c_str();
}

TEST(Frames, ShardFromSlurmAndKubernetes) {
    fakeVariables() = {};
    EXPECT_EQ(shardFromEnvironment(lookup).count, 1);
    fakeVariables() = {{"SLURM_ARRAY_TASK_ID", "5"},
                       {"SLURM_ARRAY_TASK_MIN", "4"},
                       {"SLURM_ARRAY_TASK_COUNT", "3"}};
    Shard s = shardFromEnvironment(lookup);
    EXPECT_EQ(s.index, 1);
    EXPECT_EQ(s.count, 3);
    fakeVariables() = {{"JOB_COMPLETION_INDEX", "2"}, {"QJULIA_SHARD_COUNT", "4"}};
    s = shardFromEnvironment(lookup);
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 4);
    fakeVariables() = {{"JOB_COMPLETION_INDEX", "2"}};
    EXPECT_THROW(shardFromEnvironment(lookup), UsageError);
    fakeVariables() = {{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};
    EXPECT_THROW(shardFromEnvironment(lookup), UsageError);
}

TEST(Frames, OutputNames) {
    const OutputPattern frames("out/shot_####.exr");
    EXPECT_EQ(frames.pathFor({7}), "out/shot_0007.exr");
    EXPECT_EQ(frames.pathFor({12345}), "out/shot_12345.exr");
    EXPECT_EQ(frames.manifestPath(), "out/shot.manifest.json");
    const OutputPattern grid("grid/c_##.png");
    EXPECT_EQ(grid.pathFor({3, 11}), "grid/c_03_11.png");
    EXPECT_EQ(grid.manifestPath(), "grid/c.manifest.json");
    const OutputPattern plain("out/render.exr");
    EXPECT_EQ(plain.pathFor({2}), "out/render_0002.exr");
    EXPECT_EQ(OutputPattern("####.exr").manifestPath(), "frames.manifest.json");
    EXPECT_THROW(OutputPattern("out/##/x_#.exr"), UsageError);
}

// ---- Manifest --------------------------------------------------------------------------------

TEST(Manifest, ConcurrentWritersLoseNoRecord) {
    const std::string dir = ::testing::TempDir() + "/qjulia_manifest";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/shot.manifest.json";
    const ManifestInfo info{"scene.toml", dir + "/shot_####.exr", 200};
    // Each writer opens its own lock descriptor, as separate processes do.
    std::vector<std::thread> writers;
    for (int w = 0; w < 4; ++w)
        writers.emplace_back([&, w] {
            for (int f = w; f < 200; f += 4)
                updateManifest(
                    path, info,
                    {{f, "done", "x", "host", fmt::format("{}/4", w), "h", utcNow(), 0.5, ""}});
        });
    for (std::thread& t : writers) t.join();
    const std::map<int, FrameRecord> records = readManifest(path);
    ASSERT_EQ(records.size(), 200u);
    for (const auto& [item, record] : records) {
        EXPECT_EQ(record.status, "done");
        EXPECT_EQ(record.shard, fmt::format("{}/4", item % 4));
    }
    // A later record of the same frame replaces the earlier one.
    updateManifest(path, info, {{5, "failed", "x", "other", "1/4", "h", utcNow(), 0, "disk full"}});
    EXPECT_EQ(readManifest(path).at(5).error, "disk full");
    EXPECT_EQ(readManifest(path).size(), 200u);
}

TEST(Manifest, ADamagedOneIsKeptBesideAndRebuiltWithAWarning) {
    const std::string dir = ::testing::TempDir() + "/qjulia_manifest_damaged";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/shot.manifest.json";
    { std::ofstream(path) << "{\"frames\": [ {\"frame\": 3,"; }  // cut off mid-write
    std::string damage;
    EXPECT_TRUE(readManifest(path, &damage).empty());
    EXPECT_FALSE(damage.empty());
    std::vector<std::string> notices;
    updateManifest(path, {"scene.toml", "shot_####.exr", 8},
                   {{1, "done", "x", "host", "0/1", "h", utcNow(), 0.5, ""}},
                   [&](const std::string& message) { notices.push_back(message); });
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_NE(notices[0].find("cannot be read"), std::string::npos) << notices[0];
    EXPECT_NE(notices[0].find(".damaged-"), std::string::npos) << notices[0];
    EXPECT_EQ(readManifest(path).size(), 1u);
    int kept = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.path().filename().string().find("shot.manifest.json.damaged-") == 0) {
            ++kept;
            std::ifstream in(entry.path());
            std::stringstream text;
            text << in.rdbuf();
            EXPECT_EQ(text.str(), "{\"frames\": [ {\"frame\": 3,");
        }
    EXPECT_EQ(kept, 1);
}

TEST(Manifest, WaitingForAnotherRunsLockIsTold) {
    const std::string dir = ::testing::TempDir() + "/qjulia_manifest_lock";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/shot.manifest.json";
    const int held = ::open((path + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(held, 0);
    ASSERT_EQ(::flock(held, LOCK_EX), 0);
    std::atomic<int> told{0};
    std::atomic<bool> done{false};
    std::thread writer([&] {
        updateManifest(path, {"scene.toml", "shot_####.exr", 8},
                       {{2, "done", "x", "host", "0/1", "h", utcNow(), 0.5, ""}},
                       [&](const std::string& message) {
                           if (message.find("waiting for") != std::string::npos) ++told;
                       });
        done = true;
    });
    for (int i = 0; i < 500 && told == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    EXPECT_EQ(told.load(), 1);
    EXPECT_FALSE(done.load()) << "the update did not wait for the lock";
    ::close(held);  // releases it
    writer.join();
    EXPECT_TRUE(done.load());
    EXPECT_EQ(readManifest(path).size(), 1u);
}

// ---- The background writer -------------------------------------------------------------------

TEST(SerialWorker, RunsTasksInOrderOneAtATimeAndFinishesThemAll) {
    std::vector<int> order;
    std::atomic<int> running{0}, overlap{0};
    {
        SerialWorker worker;
        for (int i = 0; i < 50; ++i)
            worker.submit([&, i] {
                if (running.fetch_add(1) != 0) ++overlap;
                order.push_back(i);  // only the worker's thread touches it
                std::this_thread::sleep_for(std::chrono::microseconds(100));
                running.fetch_sub(1);
            });
        worker.waitUntilAtMost(10);  // the render thread's back-pressure
        EXPECT_GE(order.size(), 40u);
        worker.drain();
        EXPECT_EQ(order.size(), 50u);
        for (int i = 0; i < 5; ++i) worker.submit([&, i] { order.push_back(50 + i); });
    }  // the destructor runs what is still queued
    ASSERT_EQ(order.size(), 55u);
    for (int i = 0; i < 55; ++i) EXPECT_EQ(order[i], i);
    EXPECT_EQ(overlap.load(), 0);
}

// ---- Contact sheets --------------------------------------------------------------------------

// A width x height PNG of one colour, through the image writer.
std::string solidImage(const std::string& path, int width, int height, float r, float g, float b) {
    util::Framebuffer fb;
    fb.width = width, fb.height = height;
    fb.rgba.resize(std::size_t(4) * width * height);
    for (std::size_t p = 0; p < fb.rgba.size() / 4; ++p) {
        fb.rgba[4 * p] = r, fb.rgba[4 * p + 1] = g, fb.rgba[4 * p + 2] = b;
        fb.rgba[4 * p + 3] = 1;
    }
    io::WriteRequest request;
    request.framebuffer = &fb;
    request.fullWidth = width, request.fullHeight = height;
    io::writeImage(path, request);
    return path;
}

TEST(ContactSheet, LaysTheCellsOutInRowsWithTheirColours) {
    const std::string dir = ::testing::TempDir() + "/qjulia_sheet";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    // Linear 1.0 and 0.0 are sRGB 1.0 and 0.0 whatever the curve, so each cell's centre is exact.
    const std::vector<SheetCell> cells{{solidImage(dir + "/a.png", 40, 30, 1, 0, 0), "red"},
                                       {solidImage(dir + "/b.png", 40, 30, 0, 1, 0), "green"},
                                       {solidImage(dir + "/c.png", 40, 30, 0, 0, 1), "blue"}};
    const std::string sheetPath = dir + "/sheet.png";
    writeContactSheet(sheetPath, cells, 2);
    OIIO::ImageBuf sheet(sheetPath);
    ASSERT_TRUE(sheet.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << sheet.geterror();
    const int gap = 4;
    // Two columns, two rows: the width is exact, the height holds two rows of cells and labels.
    EXPECT_EQ(sheet.spec().width, 2 * (40 + gap) + gap);
    EXPECT_GT(sheet.spec().height, 2 * (30 + gap) + gap);
    const int rowHeight = (sheet.spec().height - gap) / 2;
    auto centre = [&](int column, int row) {
        float pixel[3];
        sheet.getpixel(gap + column * (40 + gap) + 20, gap + row * rowHeight + 15, pixel, 3);
        return std::array<float, 3>{pixel[0], pixel[1], pixel[2]};
    };
    EXPECT_EQ(centre(0, 0), (std::array<float, 3>{1, 0, 0}));
    EXPECT_EQ(centre(1, 0), (std::array<float, 3>{0, 1, 0}));
    EXPECT_EQ(centre(0, 1), (std::array<float, 3>{0, 0, 1}));
    // The empty fourth cell is the background, neither black nor any cell's colour.
    const std::array<float, 3> empty = centre(1, 1);
    EXPECT_GT(empty[0], 0.f);
    EXPECT_LT(empty[0], 0.5f);
    EXPECT_EQ(empty[0], empty[1]);
}

TEST(ContactSheet, AMissingImageFailsAndLeavesThePreviousSheet) {
    const std::string dir = ::testing::TempDir() + "/qjulia_sheet_missing";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string sheetPath = dir + "/sheet.png";
    writeContactSheet(sheetPath, {{solidImage(dir + "/a.png", 8, 8, 1, 1, 1), "a"}}, 1);
    const auto before = std::filesystem::file_size(sheetPath);
    EXPECT_THROW(writeContactSheet(sheetPath, {{dir + "/a.png", "a"}, {dir + "/gone.png", "b"}}, 2),
                 IoError);
    EXPECT_THROW(writeContactSheet(sheetPath, {}, 2), IoError);
    EXPECT_EQ(std::filesystem::file_size(sheetPath), before);
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 2) << "a temporary file was left behind";
}

}  // namespace
}  // namespace qjulia::anim
