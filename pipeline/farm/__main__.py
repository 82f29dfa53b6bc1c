"""``python -m pipeline.farm JOB_FOLDER``: run a saved job (what ``farm submit --detach`` starts)."""
import sys

from pipeline.farm.runner import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
