#pragma once
// DerivedCache: what the store builds from a planning map (its roadway graph, its
// hierarchical search, its view tiles), kept while that map is: entries hold the map only
// weakly, so one whose map has left the planning-map cache goes at the next look-up.
#include <list>
#include <memory>
#include <mutex>

#include "engine/global/planning_map.hpp"

namespace drift::app {

template <class T>
class DerivedCache {
 public:
  // The value built from `map`, building it (outside the lock, as planning maps are built:
  // a rare double build is cheaper than holding every request behind one) when absent.
  template <class Build>
  std::shared_ptr<const T> get(std::mutex& mutex, const std::shared_ptr<const PlanningMap>& map, Build build) {
    {
      std::lock_guard lock(mutex);
      entries_.remove_if([](const Entry& e) { return e.from.expired(); });
      for (const Entry& e : entries_) {
        if (e.from.lock() == map) return e.value;
      }
    }
    std::shared_ptr<const T> value = build();
    std::lock_guard lock(mutex);
    entries_.push_back({map, value});
    return value;
  }

 private:
  struct Entry {
    std::weak_ptr<const PlanningMap> from;
    std::shared_ptr<const T> value;
  };
  std::list<Entry> entries_;
};

}  // namespace drift::app
