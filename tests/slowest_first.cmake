# Read by ctest after the discovered tests (TEST_INCLUDE_FILES): the slowest tests get a
# cost, so that a parallel run starts them first instead of ending on one of them alone
# (a fresh clone has no timings of an earlier run). Costs are seconds on the 2-core
# machine, release or sanitizer build, whichever is slower. (ExperimentsTest, added after
# this file is read, has its cost in CMakeLists.txt.)
set(drift_costs
  [=[LargeMaps/ControllerComparison.ImprovedDeviatesLessAndPredictionCutsCollisions/"mine_b"]=] 90
  [=[ExperimentsCommand.WritesTheReportAndShowsProgress]=] 41
  [=[CrashSafety.KilledAtAnyMomentOfAMapWriteLeavesTheMapWholeOrAbsent]=] 37
  [=[BundledMaps/AcceptedStarts.TheRobotAlwaysDrivesAway/"demo"]=] 36
  [=[CorridorSearch.CostsWhatTheFullSearchCostsOnTheBundledMapsAndGeneratedLevels]=] 34
  [=[CloudTerrain.AnExtentOverAKilometreImports]=] 28
  [=[BundledMaps/AgainstBgl.SamePathCostOnRandomPairs/"demo"]=] 17
  [=[BundledMaps/AgainstBgl.SamePathCostOnRandomPairs/"mine_b"]=] 12
  [=[BundledMaps/AgainstBgl.SamePathCostOnRandomPairs/"mine_a"]=] 10
)
list(LENGTH drift_costs drift_n)
math(EXPR drift_last "${drift_n} - 1")
foreach(i RANGE 0 ${drift_last} 2)
  math(EXPR j "${i} + 1")
  list(GET drift_costs ${i} drift_name)
  list(GET drift_costs ${j} drift_cost)
  set_tests_properties("${drift_name}" PROPERTIES COST ${drift_cost})
endforeach()
