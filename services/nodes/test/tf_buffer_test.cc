// The tf tree of the planner: composition against hand-computed poses,
// chains through several frames, static and dynamic transforms, and the
// input it refuses.
#include "services/nodes/tf_buffer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sigmaplan::nodes {
namespace {

constexpr double kTol = 1e-12;
constexpr double kMaxCoordinate = 1e6;
constexpr std::int64_t kSecond = 1'000'000'000;

msgs::TransformStamped Tf(const std::string& parent, const std::string& child, double x, double y,
                          double yaw, std::int64_t stamp_ns = 0) {
  return {{stamp_ns, parent}, child, {x, y, yaw}};
}

void ExpectPose(const Transform2& t, double x, double y, double yaw) {
  EXPECT_NEAR(t.x, x, kTol);
  EXPECT_NEAR(t.y, y, kTol);
  EXPECT_NEAR(t.yaw, yaw, kTol);
}

// By hand: odom sits at (1, 2) in map, turned by 90°; a point (3, 0) of odom
// is (1, 2) + (0, 3) = (1, 5) in map, and odom's heading 0 is map's 90°.
TEST(TfBuffer, ComposeAndInverseByHand) {
  const Transform2 map_odom{1.0, 2.0, M_PI / 2};
  ExpectPose(Compose(map_odom, {3.0, 0.0, 0.0}), 1.0, 5.0, M_PI / 2);
  ExpectPose(Compose(map_odom, Inverse(map_odom)), 0.0, 0.0, 0.0);
  ExpectPose(Compose(Inverse(map_odom), map_odom), 0.0, 0.0, 0.0);
  // Headings stay in (-pi, pi].
  ExpectPose(Compose({0, 0, 3.0}, {0, 0, 3.0}), 0.0, 0.0, 6.0 - 2 * M_PI);
  // The identity changes no bit (the lockstep pipeline relies on it).
  const Transform2 p{0.1234567, -7.654321, 0.3};
  const Transform2 q = Compose(Inverse(Transform2{}), Compose(Transform2{}, p));
  EXPECT_EQ(q.x, p.x);
  EXPECT_EQ(q.y, p.y);
  EXPECT_EQ(q.yaw, p.yaw);
}

// map -> odom (static) -> base_link (dynamic), and a sensor frame on
// base_link: lookups up, down and across the tree.
TEST(TfBuffer, ChainsOfFrames) {
  TfBuffer tf;
  std::string why;
  ASSERT_TRUE(tf.Set(Tf("map", "odom", 1.0, 2.0, M_PI / 2), true, kMaxCoordinate, &why));
  ASSERT_TRUE(
      tf.Set(Tf("odom", "base_link", 3.0, 0.0, 0.0, 5 * kSecond), false, kMaxCoordinate, &why));
  ASSERT_TRUE(tf.Set(Tf("base_link", "laser", 0.5, 0.0, M_PI), true, kMaxCoordinate, &why));
  Transform2 t;
  ASSERT_TRUE(tf.Lookup("map", "odom", 0, 0, &t, &why)) << why;  // static: any time
  ExpectPose(t, 1.0, 2.0, M_PI / 2);
  ASSERT_TRUE(tf.Lookup("map", "base_link", 5 * kSecond, 0, &t, &why)) << why;
  ExpectPose(t, 1.0, 5.0, M_PI / 2);
  ASSERT_TRUE(tf.Lookup("map", "laser", 5 * kSecond, 0, &t, &why)) << why;
  ExpectPose(t, 1.0, 5.5, -M_PI / 2);
  ASSERT_TRUE(tf.Lookup("laser", "map", 5 * kSecond, 0, &t, &why)) << why;
  const Transform2 back = Compose(t, Transform2{1.0, 5.5, -M_PI / 2});
  ExpectPose(back, 0.0, 0.0, 0.0);
  ASSERT_TRUE(tf.Lookup("map", "map", 0, 0, &t, &why));
  ExpectPose(t, 0.0, 0.0, 0.0);
  EXPECT_EQ(tf.frames(), 3u);
}

// A dynamic transform is used only near its stamp; a late (older) one does
// not replace a newer one; unknown frames have no transform.
TEST(TfBuffer, DynamicTransformsAgeAndUnknownFrames) {
  TfBuffer tf;
  std::string why;
  ASSERT_TRUE(tf.Set(Tf("map", "odom", 1.0, 0.0, 0.0, 10 * kSecond), false, kMaxCoordinate, &why));
  ASSERT_TRUE(tf.Set(Tf("map", "odom", 2.0, 0.0, 0.0, 9 * kSecond), false, kMaxCoordinate, &why));
  Transform2 t;
  ASSERT_TRUE(tf.Lookup("map", "odom", 10 * kSecond + kSecond / 2, kSecond / 2, &t, &why));
  EXPECT_EQ(t.x, 1.0);  // the newer one kept
  EXPECT_FALSE(tf.Lookup("map", "odom", 12 * kSecond, kSecond / 2, &t, &why));
  EXPECT_NE(why.find("the transform map -> odom is stamped 2000 ms before the time it is used at"),
            std::string::npos)
      << why;
  EXPECT_FALSE(tf.Lookup("map", "odom", 8 * kSecond, kSecond / 2, &t, &why));
  EXPECT_FALSE(tf.Lookup("map", "elsewhere", 10 * kSecond, kSecond, &t, &why));
  EXPECT_NE(why.find("no transform from 'elsewhere' to 'map'"), std::string::npos) << why;
}

TEST(TfBuffer, RefusesBadTransforms) {
  TfBuffer tf;
  std::string why;
  EXPECT_FALSE(tf.Set(Tf("", "odom", 0, 0, 0), false, kMaxCoordinate, &why));
  EXPECT_FALSE(tf.Set(Tf("odom", "odom", 0, 0, 0), false, kMaxCoordinate, &why));
  EXPECT_NE(why.find("to itself"), std::string::npos);
  EXPECT_FALSE(tf.Set(Tf("map", "odom", NAN, 0, 0), false, kMaxCoordinate, &why));
  EXPECT_FALSE(tf.Set(Tf("map", "odom", 0, 0, INFINITY), false, kMaxCoordinate, &why));
  EXPECT_FALSE(tf.Set(Tf("map", "odom", 2e6, 0, 0), false, kMaxCoordinate, &why));
  // Frame ids of a peer's making, too long to keep.
  const std::string long_id(TfBuffer::kMaxFrameIdLength + 1, 'f');
  EXPECT_FALSE(tf.Set(Tf("map", long_id, 0, 0, 0), true, kMaxCoordinate, &why));
  EXPECT_NE(why.find("a frame id of 257 bytes"), std::string::npos) << why;
  EXPECT_FALSE(tf.Set(Tf(long_id, "odom", 0, 0, 0), false, kMaxCoordinate, &why));
  EXPECT_EQ(tf.frames(), 0u);
  EXPECT_TRUE(tf.Set(Tf("map", long_id.substr(1), 0, 0, 0), true, kMaxCoordinate, &why)) << why;
  // A loop: map -> odom -> base_link, then base_link -> map.
  ASSERT_TRUE(tf.Set(Tf("map", "odom", 0, 0, 0), true, kMaxCoordinate, &why));
  ASSERT_TRUE(tf.Set(Tf("odom", "base_link", 0, 0, 0), true, kMaxCoordinate, &why));
  EXPECT_FALSE(tf.Set(Tf("base_link", "map", 0, 0, 0), true, kMaxCoordinate, &why));
  EXPECT_NE(why.find("loop"), std::string::npos) << why;
  // A flood of frames stops at kMaxFrames; known frames still update.
  for (std::size_t i = tf.frames(); i < TfBuffer::kMaxFrames; ++i) {
    ASSERT_TRUE(tf.Set(Tf("map", "f" + std::to_string(i), 0, 0, 0), true, kMaxCoordinate, &why));
  }
  EXPECT_FALSE(tf.Set(Tf("map", "one_too_many", 0, 0, 0), true, kMaxCoordinate, &why));
  EXPECT_TRUE(tf.Set(Tf("map", "odom", 1, 0, 0), true, kMaxCoordinate, &why));
}

}  // namespace
}  // namespace sigmaplan::nodes
