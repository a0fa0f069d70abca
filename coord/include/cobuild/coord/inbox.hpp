#pragma once
// A robot's inbox of one step, viewed in place: the messages it received, in delivery order,
// either a contiguous run of messages or a list of positions in a store of the step's messages
// (the medium's, where a broadcast heard by a thousand robots is stored once, not copied a
// thousand times).
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <vector>

#include "cobuild/coord/message.hpp"

namespace cobuild::coord {

class Inbox {
 public:
  class iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Message;
    using difference_type = std::ptrdiff_t;
    using pointer = const Message*;
    using reference = const Message&;

    iterator() = default;
    iterator(const Inbox* inbox, std::size_t at) : inbox_(inbox), at_(at) {}
    reference operator*() const { return (*inbox_)[at_]; }
    pointer operator->() const { return &(*inbox_)[at_]; }
    iterator& operator++() {
      ++at_;
      return *this;
    }
    iterator operator++(int) {
      iterator before = *this;
      ++at_;
      return before;
    }
    bool operator==(const iterator& other) const { return at_ == other.at_; }

   private:
    const Inbox* inbox_ = nullptr;
    std::size_t at_ = 0;
  };

  Inbox() = default;
  // Every message of `messages`, in order.
  Inbox(std::span<const Message> messages) : store_(messages), size_(messages.size()) {}
  Inbox(const std::vector<Message>& messages) : Inbox(std::span<const Message>(messages)) {}
  // store[order[0]], store[order[1]], ...: every position must be within `store`.
  Inbox(std::span<const Message> store, std::span<const std::uint32_t> order)
      : store_(store), order_(order.data()), size_(order.size()) {}

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Message& operator[](std::size_t i) const {
    return order_ != nullptr ? store_[order_[i]] : store_[i];
  }
  iterator begin() const { return {this, 0}; }
  iterator end() const { return {this, size_}; }

 private:
  std::span<const Message> store_;
  const std::uint32_t* order_ = nullptr;  // none: store_ itself, in order
  std::size_t size_ = 0;
};

}  // namespace cobuild::coord
