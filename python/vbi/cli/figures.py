"""vbi figures: the paper's Figs. 5 and 7, FE scheme (FMU) over the semi-theoretical scheme."""
from __future__ import annotations

from pathlib import Path

from .options import Formatter, finite, model_of


def add(sub, parents) -> None:
    p = sub.add_parser(
        "figures", parents=[parents["common"]], formatter_class=Formatter,
        help="the paper's Figs. 5 and 7: FE scheme (FMU) vs semi-theoretical (Rust core)",
        description="Runs the five paper cases through the FMU and overlays them on the "
                    "semi-theoretical scheme's CSVs that `cargo build --release -p "
                    "vbi-validation --bin validation_study && "
                    "target/release/validation_study --out-dir "
                    "out/validation` writes. Prints, and writes into --doc, max_t |FE - semi| / "
                    "max_t |semi| per curve.")
    p.add_argument("--semi-dir", default="out/validation",
                   help="folder of the <case>_semi.csv files of validation_study")
    p.add_argument("--semi-dt", type=finite, default=2e-5,
                   help="the semi-theoretical run's time step (s; validation_study --semi-dt), "
                        "for the legend")
    p.add_argument("--figures", default=None,
                   help="folder of fig5_ex1.png and fig7_ex2.png (default: out/figures)")
    p.add_argument("--doc", default=None,
                   help="Markdown table to write (default: <figures>/paper-figures.md)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..extras import require
    from ..paths import out_dir

    require("matplotlib", "vbi figures")
    from ..figures import paper_figures, write_doc

    figures = out_dir(args.figures, "figures", "--figures")
    doc = Path(args.doc) if args.doc is not None else figures / "paper-figures.md"
    semi = Path(args.semi_dir)
    model = model_of(args)
    try:
        rows, paths = paper_figures(model, semi, figures, args.semi_dt)
    finally:
        model.close()
    for ex, case, ch, d, peak in rows:
        print(f"  {case:<10} {ch:<12} peak {peak:.4e}   max diff / peak {100 * d:7.3f} %")
    write_doc(doc, rows, paths, semi, args.semi_dt)
    print(f"vbi figures: wrote {', '.join(str(p) for p in paths)}, {doc}")
    return 0
