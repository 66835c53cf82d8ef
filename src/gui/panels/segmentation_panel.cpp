#include "gui/panels/segmentation_panel.h"

#include <QApplication>
#include <QClipboard>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "gui/app/session.h"

namespace pcan::gui {

namespace {

constexpr core::PrimitiveType kTypes[] = {core::PrimitiveType::Plane, core::PrimitiveType::Sphere,
                                          core::PrimitiveType::Cylinder, core::PrimitiveType::Cone,
                                          core::PrimitiveType::Torus};
enum Column { Type, Coverage, Error, Visualise, ShowError, Accept, Copy, Columns };

QString vectorText(double x, double y, double z) {
  return QStringLiteral("(%1, %2, %3)").arg(x, 0, 'f', 4).arg(y, 0, 'f', 4).arg(z, 0, 'f', 4);
}

}  // namespace

QString coefficientsText(const core::Primitive& p) {
  const auto& a = p.parameters;
  switch (p.type) {
    case core::PrimitiveType::Plane:
      return QObject::tr("normal %1, offset %2 m (n.x + d = 0)").arg(vectorText(a[0], a[1], a[2])).arg(a[3], 0, 'f', 4);
    case core::PrimitiveType::Sphere:
      return QObject::tr("centre %1 m, radius %2 m").arg(vectorText(a[0], a[1], a[2])).arg(a[3], 0, 'f', 4);
    case core::PrimitiveType::Cylinder:
      return QObject::tr("axis through %1 m along %2, radius %3 m")
          .arg(vectorText(a[0], a[1], a[2]), vectorText(a[3], a[4], a[5]))
          .arg(a[6], 0, 'f', 4);
    case core::PrimitiveType::Cone:
      return QObject::tr("apex %1 m, axis %2, half angle %3\u00b0")
          .arg(vectorText(a[0], a[1], a[2]), vectorText(a[3], a[4], a[5]))
          .arg(a[6] * 180 / 3.14159265358979, 0, 'f', 2);
    case core::PrimitiveType::Torus:
      return QObject::tr("centre %1 m, axis %2, radii %3 and %4 m")
          .arg(vectorText(a[0], a[1], a[2]), vectorText(a[3], a[4], a[5]))
          .arg(a[6], 0, 'f', 4)
          .arg(a[7], 0, 'f', 4);
  }
  return {};
}

SegmentationPanel::SegmentationPanel(Session& session, QWidget* parent) : QWidget(parent), m_session(session) {
  const auto metres = [](const char* name) {
    auto* s = new QDoubleSpinBox;
    s->setObjectName(name);
    s->setRange(0.0001, 100);
    s->setDecimals(4);
    s->setSingleStep(0.005);
    s->setSuffix(tr(" m"));
    return s;
  };
  m_epsilon = metres("epsilon");
  m_epsilon->setToolTip(tr("A point's largest distance from its plane (\u03b5)"));
  m_clusterEpsilon = metres("clusterEpsilon");
  m_clusterEpsilon->setToolTip(tr("The largest gap inside one plane's points (cluster \u03b5)"));
  m_normalAngle = new QDoubleSpinBox;
  m_normalAngle->setObjectName("normalAngle");
  m_normalAngle->setRange(1, 90);
  m_normalAngle->setDecimals(1);
  m_normalAngle->setSuffix(QStringLiteral("\u00b0"));
  m_normalAngle->setToolTip(tr("A point's normal's largest angle from its plane's"));
  m_minPoints = new QSpinBox;
  m_minPoints->setObjectName("minPoints");
  m_minPoints->setRange(3, std::numeric_limits<int>::max());
  m_minPoints->setToolTip(tr("The fewest points a plane may have"));
  m_probability = new QDoubleSpinBox;
  m_probability->setObjectName("probability");
  m_probability->setRange(1, 100);
  m_probability->setDecimals(0);
  m_probability->setSuffix(tr(" %"));
  m_probability->setToolTip(tr("The chance of missing the largest plane that RANSAC accepts (lower: slower, surer)"));
  auto* reset = new QPushButton(tr("Reset"));
  reset->setObjectName("resetParameters");
  reset->setToolTip(tr("The defaults this cloud gives (thesis table 5.1)"));
  m_detect = new QPushButton(tr("Detect planes"));
  m_detect->setObjectName("detectPlanes");
  m_detect->setToolTip(tr("Over the points nobody has labelled yet, on a worker (Ctrl+P)"));
  m_fit = new QPushButton(tr("Fit shapes to the checked groups"));
  m_fit->setObjectName("fitShapes");
  m_summary = new QLabel(tr("Check groups in the groups panel, then fit shapes to their points."));
  m_summary->setObjectName("fitSummary");
  m_summary->setWordWrap(true);
  m_table = new QTableWidget(6, Columns);
  m_table->setObjectName("fitTable");
  m_table->setHorizontalHeaderLabels({tr("Shape"), tr("Coverage"), tr("RMS error"), {}, {}, {}, {}});
  m_table->verticalHeader()->hide();
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->setSelectionMode(QAbstractItemView::NoSelection);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  for (int row = 0; row < 6; ++row) {
    const std::optional<core::PrimitiveType> type = row < 5 ? std::optional(kTypes[row]) : std::nullopt;
    m_table->setItem(row, Type, new QTableWidgetItem(type ? QString::fromUtf8(core::primitiveTypeName(*type).data(),
                                                                               static_cast<int>(core::primitiveTypeName(*type).size()))
                                                          : tr("quadric")));
    m_table->setItem(row, Coverage, new QTableWidgetItem);
    m_table->setItem(row, Error, new QTableWidgetItem);
    const auto button = [&](int column, const QString& text, const QString& tip, auto slot) {
      auto* b = new QPushButton(text);
      b->setObjectName(QStringLiteral("fit%1_%2").arg(row).arg(column));
      b->setToolTip(tip);
      b->setEnabled(false);
      connect(b, &QPushButton::clicked, this, slot);
      m_table->setCellWidget(row, column, b);
    };
    button(Visualise, tr("Visualise"), tr("Its inliers selected"), [this, type] { emit visualiseRequested(type); });
    button(ShowError, tr("Show error"), tr("Each point coloured by its distance from the shape"),
           [this, type] { emit showErrorRequested(type); });
    if (type) {
      button(Accept, tr("Accept"), tr("Its inliers into a new group carrying the shape (one undo step)"),
             [this, t = *type] { emit acceptRequested(t); });
    }
    button(Copy, tr("Copy"), tr("Its coefficients to the clipboard"), [this, row] {
      QApplication::clipboard()->setText(m_table->item(row, Type)->toolTip());
    });
  }
  connect(reset, &QPushButton::clicked, this, &SegmentationPanel::resetToDefaults);
  connect(m_detect, &QPushButton::clicked, this, &SegmentationPanel::detectPlanesRequested);
  connect(m_fit, &QPushButton::clicked, this, &SegmentationPanel::fitRequested);
  connect(&session, &Session::documentReplaced, this, [this] {
    resetToDefaults();
    setReport(std::nullopt);
  });

  auto* form = new QFormLayout;
  form->addRow(tr("\u03b5"), m_epsilon);
  form->addRow(tr("Cluster \u03b5"), m_clusterEpsilon);
  form->addRow(tr("Normal angle"), m_normalAngle);
  form->addRow(tr("Minimum points"), m_minPoints);
  form->addRow(tr("Probability"), m_probability);
  auto* planeButtons = new QHBoxLayout;
  planeButtons->addWidget(reset);
  planeButtons->addWidget(m_detect);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(new QLabel(tr("<b>Plane detection</b> (the whole cloud)")));
  layout->addLayout(form);
  layout->addLayout(planeButtons);
  layout->addSpacing(8);
  layout->addWidget(new QLabel(tr("<b>Shapes</b> (the checked groups)")));
  layout->addWidget(m_fit);
  layout->addWidget(m_summary);
  layout->addWidget(m_table, 1);
  resetToDefaults();
}

void SegmentationPanel::resetToDefaults() {
  // Thesis table 5.1, from the open cloud: 1 % of its bounding box's diagonal, 1 % of its points.
  double diagonal = 1;
  std::size_t points = 100;
  if (const document::Document* doc = m_session.document()) {
    const core::PointCloud& c = doc->dataset().cloud;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    for (const core::Vec3f& p : c.positions) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      lo = lo.cwiseMin(Eigen::Vector3f(p.x, p.y, p.z));
      hi = hi.cwiseMax(Eigen::Vector3f(p.x, p.y, p.z));
    }
    if ((hi.array() >= lo.array()).all()) diagonal = static_cast<double>((hi - lo).norm());
    points = c.pointCount();
  }
  const segmentation::PlaneDetectionOptions defaults;
  m_epsilon->setValue(0.01 * diagonal);
  m_clusterEpsilon->setValue(0.01 * diagonal);
  m_normalAngle->setValue(defaults.normalThresholdDeg);
  m_minPoints->setValue(static_cast<int>(std::max<std::size_t>(3, points / 100)));
  m_probability->setValue(defaults.probability * 100);
}

segmentation::PlaneDetectionOptions SegmentationPanel::planeOptions() const {
  segmentation::PlaneDetectionOptions o;
  o.epsilonM = m_epsilon->value();
  o.clusterEpsilonM = m_clusterEpsilon->value();
  o.normalThresholdDeg = m_normalAngle->value();
  o.minPoints = static_cast<std::size_t>(m_minPoints->value());
  o.probability = m_probability->value() / 100;
  return o;
}

void SegmentationPanel::setBusy(bool busy) {
  m_detect->setEnabled(!busy);
  m_fit->setEnabled(!busy);
}

void SegmentationPanel::setReport(std::optional<segmentation::FitReport> report) {
  m_report = std::move(report);
  for (int row = 0; row < 6; ++row) {
    const segmentation::ShapeFit* fit = m_report && row < 5 ? m_report->fit(kTypes[row]) : nullptr;
    const bool quadric = row == 5 && m_report && m_report->quadric.found;
    const bool found = (fit && fit->found) || quadric;
    const bool recommended = fit && m_report->recommended == fit->type;
    QTableWidgetItem* name = m_table->item(row, Type);
    QFont font = name->font();
    font.setBold(recommended);
    name->setFont(font);
    const QString typeName = row < 5 ? QString::fromUtf8(core::primitiveTypeName(kTypes[row]).data()) : tr("quadric");
    name->setText(recommended ? typeName + tr(" \u2605 recommended") : typeName);
    QString coefficients;
    if (fit && fit->found) coefficients = coefficientsText(fit->primitive);
    if (quadric) {
      QStringList c;
      for (double v : m_report->quadric.coefficients) c << QString::number(v, 'g', 6);
      coefficients = tr("coefficients %1").arg(c.join(", "));
    }
    name->setToolTip(coefficients);
    const double coverage = quadric ? 1.0 : fit ? fit->coverage : 0;
    const double mse = quadric ? m_report->quadric.meanSquaredErrorM2 : fit ? fit->meanSquaredErrorM2 : 0;
    m_table->item(row, Coverage)->setText(found ? QStringLiteral("%1 %").arg(coverage * 100, 0, 'f', 1) : QString());
    m_table->item(row, Error)->setText(found ? tr("%1 mm").arg(std::sqrt(mse) * 1000, 0, 'f', 2) : QString());
    for (int column = Visualise; column <= Copy; ++column) {
      if (QWidget* b = m_table->cellWidget(row, column)) b->setEnabled(found && !(quadric && column == Visualise));
    }
  }
  if (!m_report) {
    m_summary->setText(tr("Check groups in the groups panel, then fit shapes to their points."));
    return;
  }
  QString text = tr("%1 points; \u03b5 %2 mm, cluster \u03b5 %3 mm, noise %4 mm, at least %5 points")
                     .arg(m_report->selection.size())
                     .arg(m_report->epsilonM * 1000, 0, 'f', 1)
                     .arg(m_report->clusterEpsilonM * 1000, 0, 'f', 1)
                     .arg(m_report->noiseM * 1000, 0, 'f', 1)
                     .arg(m_report->minPoints);
  if (m_report->whyNoRecommendation) text += tr("; nothing recommended: %1").arg(QString::fromStdString(*m_report->whyNoRecommendation));
  m_summary->setText(text);
}

}  // namespace pcan::gui
