import time
from spindlekit.assemblies import maxmill
from spindlekit.components import PDController
from spindlekit.design import tune_pd, DesignMetrics, attach_actuator, closed_loop_lines
m = DesignMetrics()
c = attach_actuator(maxmill(), "holder.b", PDController())
old = m.lines_for(c.fe()); new = closed_loop_lines(c, m, (0.0, 1e7))
print("lines", old.size, new.size)
for name, freqs in (("design lines", old), ("closed-loop lines", None)):
    t = time.time()
    pd = tune_pd(maxmill(), "holder.b", objective="minimum_stable_depth", popsize=10, maxiter=30, seed=0, freqs=freqs)
    print(name, time.time() - t, pd.derivative, pd.after["minimum_stable_depth"])
