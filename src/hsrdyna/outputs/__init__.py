"""What a case gives: its dataset and NetCDF file (:mod:`~hsrdyna.outputs.dataset`), the
observation histories (:mod:`~hsrdyna.outputs.observation`), the octave-band spectra
(:mod:`~hsrdyna.outputs.octave`) and the DAF statistics (:mod:`~hsrdyna.outputs.daf`)."""
