"""vxp: explainable visual perception.

The pipeline, one module a stage:

    observations -> tracking -> facts -> abduction -> explanation -> correction -> scoring

``vxp.api`` ties the stages together for notebooks and the CLI.
"""

__version__ = "0.1.0"
