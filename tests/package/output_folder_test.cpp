// The output-folder rules, in the library: what may be replaced or added to, and what is refused with
// nothing touched.
#include "testsupport.h"

#include "vitrine/pipeline/package/output_folder.h"

#include <gtest/gtest.h>

namespace vitrine {
namespace {

namespace fs = std::filesystem;
using pipeline::package::FolderState;
using pipeline::package::inspectFolder;
using pipeline::package::OutputFolder;
using pipeline::package::OutputMode;

Result<OutputFolder> replace(const fs::path& out, std::vector<fs::path> inputs = {}) {
    return OutputFolder::open(out, OutputMode::Replace, inputs, {}, "test");
}

// Publishes a package holding one file with `text`.
void publishPackage(const fs::path& out, const std::string& text) {
    auto f = replace(out);
    ASSERT_TRUE(f) << f.message();
    test::writeText(f->dir() / "report.json", text);
    fs::create_directories(f->dir() / "derived");
    test::writeText(f->dir() / "derived" / "low.glb", text);
    ASSERT_TRUE(f->publish());
}

std::vector<std::string> siblings(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(OutputFolder, newPackageCarriesItsManifestAndIsOurs) {
    const fs::path root = test::scratchDir("of_new");
    publishPackage(root / "pkg", "one");
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "one");
    const std::string manifest = test::readText(root / "pkg" / ".vitrine-package");
    EXPECT_NE(manifest.find("vitrine-package 1 (vitrine "), std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\nderived/low.glb\n"), std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\nreport.json\n"), std::string::npos) << manifest;
    EXPECT_EQ(inspectFolder(root / "pkg").state, FolderState::Ours);
    // Nothing else is left beside it: no staging folder, no lock.
    EXPECT_EQ(siblings(root), std::vector<std::string>{"pkg"});
}

// A link inside the package (the reconstruction's links to the corrected photos) is listed under its own
// path, so the package stays ours and the next run may replace it.
TEST(OutputFolder, aLinkInsideThePackageIsListedAsItselfAndTheNextRunReplacesIt) {
    const fs::path root = test::scratchDir("of_link");
    {
        auto f = replace(root / "pkg");
        ASSERT_TRUE(f) << f.message();
        fs::create_directories(f->dir() / "photos");
        fs::create_directories(f->dir() / "reconstruction" / "links");
        test::writeText(f->dir() / "photos" / "a.tif", "photo");
        fs::create_symlink(fs::path("..") / ".." / "photos" / "a.tif", f->dir() / "reconstruction" / "links" / "a.tif");
        ASSERT_TRUE(f->publish());
    }
    const std::string manifest = test::readText(root / "pkg" / ".vitrine-package");
    EXPECT_NE(manifest.find("\nreconstruction/links/a.tif\n"), std::string::npos) << manifest;
    EXPECT_EQ(test::readText(root / "pkg" / "reconstruction" / "links" / "a.tif"), "photo") << "the relative link survives the rename";
    EXPECT_EQ(inspectFolder(root / "pkg").state, FolderState::Ours);
    publishPackage(root / "pkg", "two");
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "two");
}

TEST(OutputFolder, replacesAnEarlierPackageWhole) {
    const fs::path root = test::scratchDir("of_replace");
    publishPackage(root / "pkg", "one");
    auto f = replace(root / "pkg");
    ASSERT_TRUE(f) << f.message();
    test::writeText(f->dir() / "report.json", "two");
    ASSERT_TRUE(f->publish());
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "two");
    EXPECT_FALSE(fs::exists(root / "pkg" / "derived" / "low.glb")) << "the earlier package's files go with it";
    EXPECT_EQ(siblings(root), std::vector<std::string>{"pkg"});
}

TEST(OutputFolder, replacesAnEmptyFolder) {
    const fs::path root = test::scratchDir("of_empty");
    fs::create_directories(root / "pkg");
    auto f = replace(root / "pkg");
    ASSERT_TRUE(f) << f.message();
    test::writeText(f->dir() / "report.json", "x");
    ASSERT_TRUE(f->publish());
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "x");
}

TEST(OutputFolder, refusesAFolderOfSomebodyElsesFiles) {
    const fs::path root = test::scratchDir("of_foreign");
    test::writeText(root / "scans" / "photo.jpg", "mine");
    auto f = replace(root / "scans");
    ASSERT_FALSE(f);
    EXPECT_NE(f.message().find("did not make"), std::string::npos) << f.message();
    EXPECT_NE(f.message().find("photo.jpg"), std::string::npos) << f.message();
    EXPECT_EQ(test::readText(root / "scans" / "photo.jpg"), "mine");
    EXPECT_EQ(siblings(root), std::vector<std::string>{"scans"}) << "nothing written beside it either";
    // Nor may anything be added to it.
    const std::string owned[] = {"derived/"};
    EXPECT_FALSE(OutputFolder::open(root / "scans", OutputMode::Add, {}, owned, "test"));
    EXPECT_EQ(siblings(root / "scans"), std::vector<std::string>{"photo.jpg"});
}

TEST(OutputFolder, refusesAPackageWithAUsersFileInIt) {
    const fs::path root = test::scratchDir("of_usersfile");
    publishPackage(root / "pkg", "one");
    test::writeText(root / "pkg" / "derived" / "my notes.txt", "keep me");
    EXPECT_EQ(inspectFolder(root / "pkg").state, FolderState::Foreign);
    auto f = replace(root / "pkg");
    ASSERT_FALSE(f);
    EXPECT_NE(f.message().find("derived/my notes.txt"), std::string::npos) << f.message();
    EXPECT_EQ(test::readText(root / "pkg" / "derived" / "my notes.txt"), "keep me");
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "one");
}

TEST(OutputFolder, refusesAFileOrALinkWhereTheFolderShouldBe) {
    const fs::path root = test::scratchDir("of_file");
    test::writeText(root / "notes.txt", "notes");
    auto f = replace(root / "notes.txt");
    ASSERT_FALSE(f);
    EXPECT_NE(f.message().find("not a folder"), std::string::npos) << f.message();
    EXPECT_EQ(test::readText(root / "notes.txt"), "notes");
    fs::create_directories(root / "real");
    fs::create_directory_symlink(root / "real", root / "link");
    EXPECT_FALSE(replace(root / "link"));
    EXPECT_TRUE(fs::is_symlink(root / "link"));
}

TEST(OutputFolder, refusesToReplaceAFolderHoldingAnInput) {
    const fs::path root = test::scratchDir("of_input");
    publishPackage(root / "pkg", "one");
    // An input inside a package of ours: replacing the package would delete it.
    auto f = replace(root / "pkg", {root / "pkg" / "derived" / "low.glb"});
    ASSERT_FALSE(f);
    EXPECT_NE(f.message().find("holds the input"), std::string::npos) << f.message();
    EXPECT_TRUE(fs::exists(root / "pkg" / "derived" / "low.glb"));
    // The input's own folder, named with a trailing slash and through "..".
    fs::create_directories(root / "empty");
    EXPECT_FALSE(replace(root / "empty/", {root / "empty" / ".." / "empty" / "scan.ply"}));
}

TEST(OutputFolder, refusesAFolderInsideAnInputFolder) {
    const fs::path root = test::scratchDir("of_inside");
    test::writeText(root / "photos" / "a.jpg", "a");
    auto f = OutputFolder::open(root / "photos" / "out", OutputMode::Add, std::vector<fs::path>{root / "photos"},
                                std::vector<std::string>{"a.tif"}, "test");
    ASSERT_FALSE(f);
    EXPECT_NE(f.message().find("inside the input folder"), std::string::npos) << f.message();
    EXPECT_FALSE(fs::exists(root / "photos" / "out"));
}

TEST(OutputFolder, aSecondConcurrentRunIsRefused) {
    const fs::path root = test::scratchDir("of_lock");
    auto first = replace(root / "pkg");
    ASSERT_TRUE(first) << first.message();
    auto second = replace(root / "pkg");
    ASSERT_FALSE(second);
    EXPECT_NE(second.message().find("another vitrine run"), std::string::npos) << second.message();
    test::writeText(first->dir() / "report.json", "first");
    ASSERT_TRUE(first->publish());
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "first");
    EXPECT_TRUE(replace(root / "pkg")) << "the lock is released once the first run has published";
}

TEST(OutputFolder, anUnpublishedRunLeavesTheEarlierPackageAndNoStaging) {
    const fs::path root = test::scratchDir("of_abandon");
    publishPackage(root / "pkg", "one");
    {
        auto f = replace(root / "pkg");
        ASSERT_TRUE(f);
        test::writeText(f->dir() / "report.json", "half");
    } // a failed run: never published
    EXPECT_EQ(test::readText(root / "pkg" / "report.json"), "one");
    EXPECT_EQ(siblings(root), std::vector<std::string>{"pkg"});
}

TEST(OutputFolder, staleStagingOfOursIsCleanedAndForeignFoldersAreNot) {
    const fs::path root = test::scratchDir("of_stale");
    // What a SIGKILLed run leaves: its staging folder, with the staging manifest.
    test::writeText(root / ".pkg.partial-999999" / ".vitrine-package", "vitrine-package 1 staging (vitrine 0)\n");
    test::writeText(root / ".pkg.partial-999999" / "master.glb", "half");
    // A look-alike name that is not ours.
    test::writeText(root / ".pkg.partial-1" / "mine.txt", "mine");
    publishPackage(root / "pkg", "one");
    EXPECT_FALSE(fs::exists(root / ".pkg.partial-999999"));
    EXPECT_TRUE(fs::exists(root / ".pkg.partial-1" / "mine.txt"));
}

TEST(OutputFolder, addRecordsWhatItOwnsBeforeWriting) {
    const fs::path root = test::scratchDir("of_add");
    publishPackage(root / "pkg", "one");
    const std::string owned[] = {"textures/", "report.json"};
    auto f = OutputFolder::open(root / "pkg", OutputMode::Add, std::vector<fs::path>{root / "pkg" / "derived" / "low.glb"}, owned, "test");
    ASSERT_TRUE(f) << f.message();
    EXPECT_EQ(f->dir(), root / "pkg");
    // Written in place; a kill now would leave files the manifest already owns.
    test::writeText(root / "pkg" / "textures" / "low_diffuse.png", "png");
    EXPECT_EQ(inspectFolder(root / "pkg").state, FolderState::Ours);
    ASSERT_TRUE(f->publish());
    // A file outside what it declared is not ours.
    test::writeText(root / "pkg" / "pictures" / "x.png", "x");
    EXPECT_EQ(inspectFolder(root / "pkg").state, FolderState::Foreign);
}

} // namespace
} // namespace vitrine
