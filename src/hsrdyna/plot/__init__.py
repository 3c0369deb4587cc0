"""Figures (matplotlib, imported when a figure is drawn): the paper's figures, the DAF
statistics against speed, a ground pass and an irregularity profile; one saver
(:func:`hsrdyna.plot.save.save_figure`)."""
