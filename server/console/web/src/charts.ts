// Small time-series charts (uPlot) of the boat detail and the server panel.
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";

export interface Series {
  label: string;
  colour: string;
}

export class TimeChart {
  private readonly plot: uPlot;

  constructor(parent: HTMLElement, title: string, series: Series[], width = 420, height = 140) {
    const options: uPlot.Options = {
      title,
      width,
      height,
      scales: { x: { time: true } },
      series: [{}, ...series.map((s) => ({ label: s.label, stroke: s.colour, width: 1.5, spanGaps: true }))],
      axes: [{ stroke: "#bbb", grid: { stroke: "#333" } }, { stroke: "#bbb", grid: { stroke: "#333" } }],
      legend: { live: false },
    };
    this.plot = new uPlot(options, [[], ...series.map(() => [])], parent);
  }

  /// x: UTC seconds; one array per series (null where there is no value).
  setData(x: number[], values: (number | null)[][]): void {
    this.plot.setData([x, ...values] as uPlot.AlignedData);
  }

  destroy(): void {
    this.plot.destroy();
  }
}
