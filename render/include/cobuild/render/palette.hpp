#pragma once
// The colours of every frame and timeline (BGR, as OpenCV stores pixels). Public so tests can
// look for a robot's colour at its position.
#include <opencv2/core.hpp>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::render::palette {

inline const cv::Scalar kBackground{44, 40, 36};  // outside the arena, panels
inline const cv::Scalar kFloor{178, 190, 198};    // arena floor: between white and black blocks
inline const cv::Scalar kWall{40, 40, 40};
inline const cv::Scalar kObstacle{95, 92, 88};
inline const cv::Scalar kSite{150, 196, 150};
inline const cv::Scalar kSlot{40, 110, 40};
inline const cv::Scalar kText{240, 240, 240};
inline const cv::Scalar kDarkText{20, 20, 20};

inline const cv::Scalar kRobotIdle{180, 130, 70};       // steel blue
inline const cv::Scalar kRobotAuctioneer{0, 140, 255};  // orange
inline const cv::Scalar kRobotLeader{170, 50, 170};     // purple
inline const cv::Scalar kRobotMember{170, 170, 0};      // teal
inline const cv::Scalar kRobotCrashedFill{30, 30, 30};  // near black body ...
inline const cv::Scalar kCrash{0, 0, 255};              // ... under a pure red X

// The paper's block kinds' default colours (a kind's colour is scene data: BlockKindSpec::color).
inline const cv::Scalar kBlockA{255, 255, 255};  // white
inline const cv::Scalar kBlockB{128, 128, 128};  // gray
inline const cv::Scalar kBlockC{0, 0, 0};        // black
inline const cv::Scalar kPlaced{0, 200, 0};      // outline of a block resting in its slot

inline const cv::Scalar kSonarCone{214, 190, 150};
inline const cv::Scalar kSonarHit{140, 60, 0};
inline const cv::Scalar kCameraFov{0, 210, 240};       // detections
inline const cv::Scalar kCameraFovEdge{90, 175, 200};  // field-of-view wedge, muted: it is large
inline const cv::Scalar kDetectionRobot{255, 120, 0};

inline const cv::Scalar kDelivered{0, 170, 0};  // solid
inline const cv::Scalar kLost{0, 0, 220};       // dashed
inline const cv::Scalar kCoalition{170, 50, 170};

inline const cv::Scalar kStatusFree{150, 150, 150};
inline const cv::Scalar kStatusAuction{0, 140, 255};
inline const cv::Scalar kStatusExecution{200, 120, 0};
inline const cv::Scalar kStatusCompleted{0, 180, 0};

inline const cv::Scalar kTimelinePaper{250, 250, 250};
inline const cv::Scalar kTimelineRow{232, 232, 232};
inline const cv::Scalar kTimelineDead{70, 70, 70};  // a crashed robot's row from its crash on

cv::Scalar role_colour(coord::Role role);
// A block kind's colour (its scene colour, as BGR).
cv::Scalar block_colour(const physics::BlockKindSpec& kind);
// A readable outline for a block of this colour on the floor: dark on light colours, light on
// dark ones.
cv::Scalar block_outline(const physics::BlockKindSpec& kind);
// Text that reads on a block of this colour.
cv::Scalar block_text(const physics::BlockKindSpec& kind);
// The marker colour of a camera detection on `channel`: its block kind's colour, or the robots'.
cv::Scalar detection_colour(const physics::WorldModel& world, int channel);
cv::Scalar status_colour(coord::TaskStatus status);
// Distinct colours for task spans, cycling after a dozen.
cv::Scalar task_colour(coord::TaskId task);

}  // namespace cobuild::render::palette
