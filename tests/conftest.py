import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

# OpenMDAO writes <problem>_out folders (coloring files, reports) into its work directory; give
# each test process its own so parallel workers never share (and race on) those files, and the
# checkout stays clean.
os.environ["OPENMDAO_WORKDIR"] = tempfile.mkdtemp(prefix="launchtraj_tests_")
