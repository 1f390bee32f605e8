# The method-of-lines integration of the BCRE/Boutreux equations (issue 4), part of silofill_continuum.
# target_sources(silofill_continuum PRIVATE src/....cpp)
