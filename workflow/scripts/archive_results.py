"""results/archive/vivnes-<version>-results.tar.gz: the result files, their manifest, the
config as read, the environment, the commit and the CPU (vivnes.pipeline.archive)."""
import yaml

from vivnes import __version__
from vivnes.pipeline.archive import commit_of, cpu_info, environment_text, provenance_text, write_archive
from vivnes.pipeline.jobrecord import job_logger


def main(path, *, config, workdir, files, log):
    extra = {"config.yaml": yaml.safe_dump(config, sort_keys=False, allow_unicode=True),
             "environment.txt": environment_text(),
             "provenance.json": provenance_text(__version__, commit_of(workdir), cpu_info())}
    write_archive(path, ".", files, extra)
    log.info("%d result files into %s", len(files), path)


if __name__ == "__main__":
    main(snakemake.output[0], config=snakemake.params.config, workdir=snakemake.params.workdir,
         files=snakemake.params.files, log=job_logger(snakemake.log[0], snakemake.params))
