"""Farm: shots -> build, render-chunk and encode tasks, run on a local process pool or Dask.

``job`` plans jobs and keeps their records, ``tasks`` is what a worker runs, ``engines`` runs
tasks, ``runner`` drives a job and reports its status, ``openjd`` exports a job as an Open Job
Description template for studio farms.
"""
