# Read by ctest after the suites (TEST_INCLUDE_FILES, tests/suite_tests.cmake): the slowest get a
# cost, so that a parallel run starts them first instead of ending on one of them alone
# (a fresh clone has no timings of an earlier run). Costs are seconds on the 2-core
# machine, release or sanitizer build, whichever is slower. (ExperimentsTest, added after
# this file is read, has its cost in CMakeLists.txt.)
set(drift_costs
  [=[LargeMaps/ControllerComparison/"mine_b"]=] 73
  [=[CloudTerrain]=] 38
  [=[CrashSafety]=] 34
  [=[CorridorSearch]=] 33
  [=[WsSession]=] 25
  [=[Simulation]=] 25
  [=[ExperimentsCommand]=] 23
  [=[Agents]=] 21
  [=[RestApi]=] 20
  [=[BundledMaps/AgainstBgl/"demo"]=] 20
  [=[RoadwayGraph]=] 17
  [=[BundledMaps/AcceptedStarts/"demo"]=] 17
  [=[FoxgloveSession]=] 16
  [=[CloudImport]=] 14
  [=[BundledMaps/AgainstBgl/"mine_b"]=] 12
  [=[Maps/MovingAiBenchmark/"random512-10-0.map"]=] 11
)
list(LENGTH drift_costs drift_n)
math(EXPR drift_last "${drift_n} - 1")
foreach(i RANGE 0 ${drift_last} 2)
  math(EXPR j "${i} + 1")
  list(GET drift_costs ${i} drift_name)
  list(GET drift_costs ${j} drift_cost)
  set_tests_properties("${drift_name}" PROPERTIES COST ${drift_cost})
endforeach()
