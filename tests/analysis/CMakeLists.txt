shallowbox_test(analysis_spectrum_test SOURCES spectrum_test.cpp LIBS shallowbox::analysis
  REPEATED "SpectralPeakInABand.PoissonBurstsAndRedNoiseGiveNoSignificantPeak")
shallowbox_test(analysis_events_test SOURCES events_test.cpp statistics_test.cpp LIBS shallowbox::analysis
  REPEATED "PowerLawFit.RecoversAKnownExponentAndAcceptsTheModel")
shallowbox_test(analysis_run_statistics_test SOURCES run_statistics_test.cpp LIBS shallowbox::analysis)
