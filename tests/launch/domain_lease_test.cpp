// Domain leases: concurrent leases differ, a released domain is reused, exact requests fail when
// taken, and large runs reserve the next domain whose ports theirs reach.
#include "flip/launch/domain_lease.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace flip::launch {
namespace {

class DomainLeaseTest : public ::testing::Test {
 protected:
  void SetUp() override { params_.lock_dir = temp_.path() / "leases"; }
  flip_test::TempDir temp_{"domain_lease"};
  DomainLeaseParams params_;
};

TEST_F(DomainLeaseTest, SpanCoversEveryParticipantPort) {
  EXPECT_EQ(domainSpan(1, 250), 1);
  EXPECT_EQ(domainSpan(120, 250), 1);  // last user unicast offset 11 + 2 * 119 = 249 < 250
  EXPECT_EQ(domainSpan(121, 250), 2);
  EXPECT_EQ(domainSpan(122, 250), 2);
  EXPECT_EQ(domainSpan(123), 1);  // the shipped profile's gain of 500
  EXPECT_EQ(domainSpan(245), 1);
  EXPECT_EQ(domainSpan(246), 2);
  EXPECT_EQ(domainSpan(1000), 5);
}

TEST_F(DomainLeaseTest, APlantedSymlinkIsNeverFollowedAndCountsAsTaken) {
  // Someone links the first domain's lock file to one of our private files.
  const std::filesystem::path secret = temp_.path() / "secret";
  std::ofstream(secret) << "key";
  std::filesystem::permissions(
      secret, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  std::filesystem::create_directories(params_.lock_dir);
  std::filesystem::create_symlink(
      secret, params_.lock_dir / ("domain-" + std::to_string(params_.first_domain) + ".lock"));
  auto lease = DomainLease::acquire(params_);
  ASSERT_TRUE(lease.ok()) << lease.error().message;
  EXPECT_EQ(lease->domain(), params_.first_domain + 1);
  EXPECT_EQ(std::filesystem::status(secret).permissions(),
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}

TEST_F(DomainLeaseTest, ASymlinkedLockDirectoryIsRefused) {
  std::filesystem::create_directories(temp_.path() / "elsewhere");
  std::filesystem::create_directory_symlink(temp_.path() / "elsewhere", params_.lock_dir);
  const auto lease = DomainLease::acquire(params_);
  ASSERT_FALSE(lease.ok());
  EXPECT_NE(lease.error().message.find("a symlink is refused"), std::string::npos)
      << lease.error().message;
}

TEST_F(DomainLeaseTest, ConcurrentLeasesGetDifferentDomains) {
  auto a = DomainLease::acquire(params_);
  auto b = DomainLease::acquire(params_);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->domain(), params_.first_domain);
  EXPECT_EQ(b->domain(), params_.first_domain + 1);
}

TEST_F(DomainLeaseTest, ReleasedDomainsAreReused) {
  int first = -1;
  {
    auto a = DomainLease::acquire(params_);
    ASSERT_TRUE(a.ok());
    first = a->domain();
  }
  auto again = DomainLease::acquire(params_);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->domain(), first);
}

TEST_F(DomainLeaseTest, ExactRequestFailsWhileTaken) {
  auto a = DomainLease::acquireExactly(params_, 42);
  ASSERT_TRUE(a.ok());
  const auto b = DomainLease::acquireExactly(params_, 42);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("domain 42"), std::string::npos);
  auto moved = std::move(*a);
  EXPECT_FALSE(DomainLease::acquireExactly(params_, 42).ok()) << "a moved lease still holds";
}

TEST_F(DomainLeaseTest, LargeRunsReserveTheNextDomainToo) {
  params_.participants = 300;
  auto big = DomainLease::acquire(params_);
  ASSERT_TRUE(big.ok());
  EXPECT_EQ(big->span(), 2);
  params_.participants = 5;
  auto small = DomainLease::acquire(params_);
  ASSERT_TRUE(small.ok());
  EXPECT_EQ(small->domain(), big->domain() + 2);
}

TEST_F(DomainLeaseTest, ReportsWhenEveryDomainIsTaken) {
  params_.first_domain = 3;
  params_.last_domain = 4;
  auto a = DomainLease::acquire(params_);
  auto b = DomainLease::acquire(params_);
  ASSERT_TRUE(a.ok() && b.ok());
  const auto c = DomainLease::acquire(params_);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("every DDS domain id in 3..4"), std::string::npos);
}

}  // namespace
}  // namespace flip::launch
