#include "services/transport/fastdds/cdr_bounds.h"

#include <deque>
#include <initializer_list>
#include <vector>

namespace sigmaplan::transport::fastdds {
namespace {

/// The serialised layout of an IDL type.
struct Layout {
  enum Kind { kPrimitive, kString, kSequence, kArray, kStruct };
  Kind kind{kPrimitive};
  std::size_t size{0};                ///< kPrimitive: 1, 2, 4 or 8 bytes (also its alignment)
  std::size_t count{0};               ///< kArray: elements
  const Layout* element{nullptr};     ///< kSequence, kArray
  std::vector<const Layout*> fields;  ///< kStruct, in order
  std::size_t min_bytes{0};           ///< the smallest serialised size, padding not counted
};

/// The layouts of idl/dds, built once. Field by field as the IDL has them:
/// keep in step with idl/dds/*/msg/*.idl (transport_test and
/// cdr_bounds_test serialise every type with every sequence filled).
class Layouts {
 public:
  Layouts() {
    const Layout* u8 = Primitive(1);   // uint8, boolean
    const Layout* u32 = Primitive(4);  // int32, uint32, float
    const Layout* u64 = Primitive(8);  // int64, uint64, double
    const Layout* str = Add({Layout::kString, 0, 0, nullptr, {}, 4});
    const Layout* time = Struct({u32, u32});  // Time_, Duration_
    const Layout* header = Struct({time, str});
    const Layout* vector3 = Struct({u64, u64, u64});  // Vector3_, Point_
    const Layout* quaternion = Struct({u64, u64, u64, u64});
    const Layout* pose = Struct({vector3, quaternion});  // Pose_, Transform_
    const Layout* pose_stamped = Struct({header, pose});
    const Layout* covariance = Array(u64, 36);
    const Layout* twist = Struct({vector3, vector3});
    const Layout* color = Struct({u32, u32, u32, u32});
    const Layout* gid = Struct({Array(u8, 24)});
    const Layout* counter = Struct({str, u64});
    const Layout* belief = Struct({u32, Array(u64, 2), Array(u64, 4), Array(u64, 2), u64});
    const Layout* doubles = Sequence(u64);
    const Layout* bytes = Sequence(u8);

    Set(msgs::MessageType::kTwist, twist);
    Set(msgs::MessageType::kPoseStamped, pose_stamped);
    Set(msgs::MessageType::kOdometry,
        Struct({header, str, Struct({pose, covariance}), Struct({twist, covariance})}));
    Set(msgs::MessageType::kPath, Struct({header, Sequence(pose_stamped)}));
    const Layout* map_meta_data = Struct({time, u32, u32, u32, pose});
    Set(msgs::MessageType::kOccupancyGrid, Struct({header, map_meta_data, bytes}));
    Set(msgs::MessageType::kClock, Struct({time}));
    const Layout* compressed_image = Struct({header, str, bytes});
    const Layout* mesh_file = Struct({str, bytes});
    const Layout* marker = Struct({header, str, u32, u32, u32, pose, vector3, color, time, u8,
                                   Sequence(vector3), Sequence(color), str, compressed_image,
                                   Sequence(Struct({u32, u32})), str, str, mesh_file, u8});
    Set(msgs::MessageType::kMarkerArray, Struct({Sequence(marker)}));
    Set(msgs::MessageType::kAgentDetections,
        Struct({header, Sequence(Struct({u32, vector3, u8, Array(u64, 4)}))}));
    Set(msgs::MessageType::kAgentBeliefs, Struct({header, u64, Sequence(belief)}));
    Set(msgs::MessageType::kRolloutRequest,
        Struct({header, u32, u64, u64, u64, u32, Array(u64, 3), Array(u64, 2), doubles,
                Sequence(belief), Sequence(Struct({str, u32, u32})), doubles, u64}));
    Set(msgs::MessageType::kRolloutCosts,
        Struct({header, u32, str, u64, u32, u32, doubles, u32, u32, u64}));
    const Layout* step = Struct({Array(u64, 2), Array(u64, 4), doubles, u64});
    Set(msgs::MessageType::kAgentForecast,
        Struct({header, u32, u64, Sequence(Struct({u32, Sequence(step)}))}));
    Set(msgs::MessageType::kPlanMsg,
        Struct({header, u32, u64, u64, Array(u64, 3), doubles, doubles, u64, u64}));
    Set(msgs::MessageType::kPlannerStatus,
        Struct({header, u32, u8, str, u64, u64, u32, u32, u32, u64,
                Sequence(Struct({str, u8, u64, u64, u64})), Sequence(counter)}));
    Set(msgs::MessageType::kWorkerStatus,
        Struct({header, str, u64, u32, u64, u64, Sequence(counter)}));
    Set(msgs::MessageType::kEstimatorStatus, Struct({header, u32, u64, Sequence(counter)}));
    Set(msgs::MessageType::kAgentStates,
        Struct({header, Sequence(Struct({u32, Array(u64, 2), Array(u64, 2)}))}));
    Set(msgs::MessageType::kParticipantEntitiesInfo,
        Struct({gid, Sequence(Struct({str, str, Sequence(gid), Sequence(gid)}))}));
    Set(msgs::MessageType::kTfMessage, Struct({Sequence(Struct({header, str, pose}))}));
  }

  const Layout* Of(msgs::MessageType type) const {
    const auto i = static_cast<std::size_t>(type);
    return i < roots_.size() ? roots_[i] : nullptr;
  }

 private:
  const Layout* Add(Layout l) {
    types_.push_back(std::move(l));
    return &types_.back();
  }
  const Layout* Primitive(std::size_t size) {
    return Add({Layout::kPrimitive, size, 0, nullptr, {}, size});
  }
  const Layout* Sequence(const Layout* element) {
    return Add({Layout::kSequence, 0, 0, element, {}, 4});
  }
  const Layout* Array(const Layout* element, std::size_t count) {
    return Add({Layout::kArray, 0, count, element, {}, count * element->min_bytes});
  }
  const Layout* Struct(std::initializer_list<const Layout*> fields) {
    std::size_t min = 0;
    for (const Layout* f : fields) min += f->min_bytes;
    return Add({Layout::kStruct, 0, 0, nullptr, fields, min});
  }
  void Set(msgs::MessageType type, const Layout* layout) {
    const auto i = static_cast<std::size_t>(type);
    if (roots_.size() <= i) roots_.resize(i + 1, nullptr);
    roots_[i] = layout;
  }

  std::deque<Layout> types_;          ///< stable addresses
  std::vector<const Layout*> roots_;  ///< by MessageType
};

/// Follows one sample; positions are relative to the end of the
/// encapsulation header, where CDR's alignment starts.
class Walker {
 public:
  Walker(const std::uint8_t* body, std::size_t size, bool little_endian)
      : body_(body), size_(size), little_(little_endian) {}

  bool Walk(const Layout& l) {
    switch (l.kind) {
      case Layout::kPrimitive:
        return Align(l.size) && Skip(l.size, "a field");
      case Layout::kString: {
        std::uint32_t length = 0;
        if (!Length(&length)) return false;
        return Skip(length, "a string");
      }
      case Layout::kArray:
        return Elements(*l.element, l.count);
      case Layout::kSequence: {
        std::uint32_t n = 0;
        if (!Length(&n)) return false;
        const std::size_t left = size_ - at_;
        if (n > 0 && static_cast<std::uint64_t>(n) * l.element->min_bytes > left) {
          why_ = "a sequence of " + std::to_string(n) + " elements of at least " +
                 std::to_string(l.element->min_bytes) + " bytes with " + std::to_string(left) +
                 " bytes left";
          too_long_ = true;
          return false;
        }
        return Elements(*l.element, n);
      }
      case Layout::kStruct:
        for (const Layout* f : l.fields) {
          if (!Walk(*f)) return false;
        }
        return true;
    }
    return false;
  }

  const std::string& why() const { return why_; }
  bool too_long() const { return too_long_; }

 private:
  bool Elements(const Layout& element, std::size_t n) {
    if (n == 0) return true;
    if (element.kind == Layout::kPrimitive) {
      // One alignment, then n values: no need to visit each.
      return Align(element.size) && Skip(n * element.size, "a sequence or array");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!Walk(element)) return false;
    }
    return true;
  }

  bool Align(std::size_t alignment) {
    const std::size_t pad = (alignment - at_ % alignment) % alignment;
    if (pad > size_ - at_) return End("padding");
    at_ += pad;
    return true;
  }

  bool Skip(std::size_t n, const char* what) {
    if (n > size_ - at_) return End(what);
    at_ += n;
    return true;
  }

  bool Length(std::uint32_t* n) {
    if (!Align(4) || 4 > size_ - at_) return End("a length");
    const std::uint8_t* p = body_ + at_;
    *n = little_ ? (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
                    std::uint32_t{p[3]} << 24)
                 : (std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 | std::uint32_t{p[1]} << 16 |
                    std::uint32_t{p[0]} << 24);
    at_ += 4;
    return true;
  }

  bool End(const char* what) {
    why_ = std::string("the sample ends inside ") + what;
    return false;
  }

  const std::uint8_t* body_;
  std::size_t size_;
  bool little_;
  std::size_t at_{0};
  std::string why_;
  bool too_long_{false};
};

}  // namespace

CdrCheck CheckSequenceLengths(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                              std::string* why) {
  static const Layouts layouts;
  const Layout* layout = layouts.Of(type);
  // CDR_BE 0x0000, CDR_LE 0x0001 and their parameter-list forms 0x0002,
  // 0x0003, which Fast CDR reads the same way for these @final types.
  if (layout == nullptr || size < 4 || data[0] != 0 || data[1] > 3) return CdrCheck::kPasses;
  Walker walker(data + 4, size - 4, (data[1] & 1) != 0);
  if (walker.Walk(*layout)) return CdrCheck::kPasses;
  *why = walker.why();
  return walker.too_long() ? CdrCheck::kSequenceTooLong : CdrCheck::kTruncated;
}

}  // namespace sigmaplan::transport::fastdds
