// SHA-256 against the FIPS 180-4 test vectors; manifests decide up-to-dateness; atomic
// writes leave the previous content when a write is abandoned.
#include <gtest/gtest.h>

#include <filesystem>

#include "dynstab/atomic_file.hpp"
#include "dynstab/manifest.hpp"

namespace fs = std::filesystem;
using namespace dynstab;

TEST(Sha256, MatchesFipsTestVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("dynstab_manifest_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(ManifestTest, StageIsUpToDateOnlyWithSameHashAndAllOutputs) {
  write_file_atomic(dir / "out.txt", "hello");
  StageInputs in;
  in.parameters = "a=1";
  Manifest m{"demo", "0", in.combined_hash(), {}, {"out.txt"}, 0.1, utc_now_iso8601()};
  write_manifest(dir, m);
  EXPECT_TRUE(stage_up_to_date(dir, "demo", in.combined_hash()));

  StageInputs changed = in;
  changed.parameters = "a=2";
  EXPECT_NE(changed.combined_hash(), in.combined_hash());
  EXPECT_FALSE(stage_up_to_date(dir, "demo", changed.combined_hash()));
  fs::remove(dir / "out.txt");
  EXPECT_FALSE(stage_up_to_date(dir, "demo", in.combined_hash()));
}

TEST_F(ManifestTest, InputFileContentChangesTheHash) {
  write_file_atomic(dir / "in.txt", "one");
  StageInputs a;
  a.add_file("in", dir / "in.txt");
  write_file_atomic(dir / "in.txt", "two");
  StageInputs b;
  b.add_file("in", dir / "in.txt");
  EXPECT_NE(a.combined_hash(), b.combined_hash());
}

TEST_F(ManifestTest, AbandonedAtomicOutputKeepsThePreviousFile) {
  write_file_atomic(dir / "result.txt", "old");
  {
    AtomicOutput out(dir / "result.txt");
    write_file_atomic(out.temp_path(), "half-written");
    // no commit(): an error was thrown in the writer
  }
  EXPECT_EQ(read_file(dir / "result.txt"), "old");
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1u) << "the temporary file must be removed";
}

TEST_F(ManifestTest, CommittedAtomicOutputReplacesTheFile) {
  write_file_atomic(dir / "result.txt", "old");
  AtomicOutput out(dir / "result.txt");
  write_file_atomic(out.temp_path(), "new");
  out.commit();
  EXPECT_EQ(read_file(dir / "result.txt"), "new");
}
