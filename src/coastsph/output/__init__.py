"""What a run writes and draws: :mod:`.writers` (VTK snapshots and images on a schedule),
:mod:`.checkpoint` (restart files, bit for bit) and :mod:`.plotting` (particle pictures, the
set-up, probe series, report figures).  Probes write their own series
(:class:`coastsph.probes.ProbeRecorder`)."""
