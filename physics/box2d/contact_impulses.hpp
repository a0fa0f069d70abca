#pragma once
// The normal impulses of the contacts of robots with blocks and with each other during one act,
// for the books of who pushed what. Internal to the box2d backend.
#include <box2d/box2d.h>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "box2d/box2d_world.hpp"

namespace cobuild::physics::box2d {

// Normal impulses through the contacts of robots with blocks and with each other during one act:
// the pushes actually made, which the invariant check attributes. Only the entries contacts
// touched are cleared and indexed, so a step costs in proportion to the contacts, not to the
// team times the blocks (or the team squared).
class ContactImpulses final : public b2ContactListener {
 public:
  void reset(std::size_t robots, std::size_t blocks) {
    if (robots != robots_ || blocks != blocks_) {
      robots_ = robots;
      blocks_ = blocks;
      on_block_.assign(robots * blocks, 0.0);
      between_.assign(robots * robots, 0.0);
      touching_.assign(blocks, {});
      pressed_by_.assign(robots, {});
    } else {
      for (std::size_t i : touched_blocks_)
        on_block_[i] = 0.0;
      for (std::size_t i : touched_pairs_)
        between_[i] = 0.0;
    }
    touched_blocks_.clear();
    touched_pairs_.clear();
  }
  void PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) override {
    const BodyRef a = body_ref(contact->GetFixtureA()->GetBody());
    const BodyRef b = body_ref(contact->GetFixtureB()->GetBody());
    double total = 0.0;
    for (int i = 0; i < impulse->count; ++i)
      total += impulse->normalImpulses[i];
    const auto index = [](const BodyRef& r) { return static_cast<std::size_t>(r.index); };
    const auto add = [](std::vector<double>& to, std::vector<std::size_t>& touched, std::size_t i,
                        double value) {
      to[i] += value;
      touched.push_back(i);
    };
    if (a.tag == BodyTag::robot && b.tag == BodyTag::robot) {
      add(between_, touched_pairs_, index(a) * robots_ + index(b), total);
      add(between_, touched_pairs_, index(b) * robots_ + index(a), total);
    } else if (a.tag == BodyTag::robot && b.tag == BodyTag::block) {
      add(on_block_, touched_blocks_, index(a) * blocks_ + index(b), total);
    } else if (b.tag == BodyTag::robot && a.tag == BodyTag::block) {
      add(on_block_, touched_blocks_, index(b) * blocks_ + index(a), total);
    }
  }
  double on(RobotId robot, int block) const {  // N s
    return on_block_[static_cast<std::size_t>(robot) * blocks_ + static_cast<std::size_t>(block)];
  }
  double between(RobotId a, RobotId b) const {  // N s
    return between_[static_cast<std::size_t>(a) * robots_ + static_cast<std::size_t>(b)];
  }
  // After the act's steps: per block the robots whose impulse on it is above zero, per robot the
  // robots whose impulse with it is, each in id order.
  void index_contacts() {
    for (std::vector<RobotId>& robots : touching_)
      robots.clear();
    for (std::vector<RobotId>& robots : pressed_by_)
      robots.clear();
    for (std::size_t i : touched_blocks_) {
      if (on_block_[i] > 0.0) touching_[i % blocks_].push_back(static_cast<RobotId>(i / blocks_));
    }
    for (std::size_t i : touched_pairs_) {
      if (between_[i] > 0.0) pressed_by_[i % robots_].push_back(static_cast<RobotId>(i / robots_));
    }
    for (auto* lists : {&touching_, &pressed_by_}) {
      for (std::vector<RobotId>& robots : *lists) {
        std::sort(robots.begin(), robots.end());
        robots.erase(std::unique(robots.begin(), robots.end()), robots.end());
      }
    }
  }
  const std::vector<RobotId>& touching(int block) const {
    return touching_[static_cast<std::size_t>(block)];
  }
  const std::vector<RobotId>& pressed_by(RobotId robot) const {
    return pressed_by_[static_cast<std::size_t>(robot)];
  }

 private:
  std::size_t robots_ = 0;
  std::size_t blocks_ = 0;
  std::vector<double> on_block_;
  std::vector<double> between_;
  std::vector<std::size_t> touched_blocks_;       // indices into on_block_ added to since the reset
  std::vector<std::size_t> touched_pairs_;        // into between_
  std::vector<std::vector<RobotId>> touching_;    // see index_contacts
  std::vector<std::vector<RobotId>> pressed_by_;  // see index_contacts
};

}  // namespace cobuild::physics::box2d
